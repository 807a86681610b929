#pragma once
// Shared helpers of the core/sim tests: the shipped walking clip, a standing "gait" (the
// neutral pose held still), and a protocol built in code.

#include <memory>
#include <string>
#include <vector>

#include "core/gait/reference_gait.h"
#include "core/sim/exo_simulation.h"
#include "core/sim/mujoco_handles.h"

namespace exo::test {

/// Pelvis height of the shipped model in its neutral pose with the soles on the floor: hip to
/// knee 0.421546, knee to ankle 0.40987, ankle to sole 0.05 (resources/model/exo_human.xml).
inline constexpr double kNeutralPelvisHeight = 0.421546 + 0.40987 + 0.05;

/// The shipped DeepMimic walking clip.
inline std::shared_ptr<const ReferenceGait> WalkingGait() {
  static const auto gait =
      std::make_shared<const ReferenceGait>(ReferenceGait::LoadDeepMimic(DefaultGaitPath()));
  return gait;
}

/// A "gait" whose every frame is the neutral pose (all 30 joints 0) at rest: Reset(any phase)
/// stands the model upright with its soles on the floor, ReferenceTargets hold it.
inline std::shared_ptr<const ReferenceGait> StandingGait() {
  std::vector<GaitFrame> frames(5);
  for (GaitFrame& f : frames) f.root_pos = Eigen::Vector3d(0, 0, kNeutralPelvisHeight);
  return std::make_shared<const ReferenceGait>(std::move(frames), 1.0);
}

/// Zero targets for all 30 joints (the neutral pose, at rest).
inline JointTargets ZeroTargets() { return JointTargets{}; }

}  // namespace exo::test
