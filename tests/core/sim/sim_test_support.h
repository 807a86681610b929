#pragma once
// Shared helpers of the core/sim tests: the shipped walking clip, a standing "gait" (the
// neutral pose held still), and a protocol built in code.

#include <cmath>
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

/// Joint indices (core/gait/joints.h) used by the standing poses.
inline constexpr std::size_t kRightHipY = 17, kRightAnkleY = 21, kLeftHipY = 24, kLeftAnkleY = 28;

/// A "gait" whose every frame is one standing pose at rest: Reset(any phase) stands the model
/// with its soles flat on the floor, ReferenceTargets (or StandingTargets) hold it.
/// lean = 0: the neutral pose (all 30 joints 0). Its CoM is 1 cm behind the ankles, 3 cm
/// from the heel edge, and whole-body PD has no balance feedback: it stands, but marginally.
/// lean > 0: quiet stance, the legs inclined forward by `lean` rad about the ankles (hip_y =
/// +lean, ankle_y = -lean), trunk upright, which brings the CoM over the middle of the feet.
inline std::shared_ptr<const ReferenceGait> StandingGait(double lean = 0.0) {
  std::vector<GaitFrame> frames(5);
  const double leg = 0.421546 + 0.40987;
  for (GaitFrame& f : frames) {
    f.root_pos = Eigen::Vector3d(0, 0, leg * std::cos(lean) + 0.05);
    f.q[kRightHipY] = f.q[kLeftHipY] = lean;
    f.q[kRightAnkleY] = f.q[kLeftAnkleY] = -lean;
  }
  return std::make_shared<const ReferenceGait>(std::move(frames), 1.0);
}

/// Quiet-stance lean that centres the CoM over the feet (see StandingGait).
inline constexpr double kQuietStanceLean = 0.05;

/// Zero targets for all 30 joints (the neutral pose, at rest).
inline JointTargets ZeroTargets() { return JointTargets{}; }

/// Targets holding StandingGait(lean).
inline JointTargets StandingTargets(double lean) {
  JointTargets t;
  t.q[kRightHipY] = t.q[kLeftHipY] = lean;
  t.q[kRightAnkleY] = t.q[kLeftAnkleY] = -lean;
  return t;
}

}  // namespace exo::test
