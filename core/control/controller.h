#pragma once
// Controllers of the exoskeleton's four joints and the model of the wearer's other 26
// (DESIGN.md "A session, as data"; issue: only the exo joints differ between controllers).

#include <cstdint>
#include <memory>
#include <string_view>

#include "core/control/robot_state.h"
#include "core/gait/exo_trajectory.h"
#include "core/gait/reference_gait.h"

namespace exo {

/// Everything a controller may read at one tick. References stay valid during Compute only.
struct ControlInput {
  const RobotState& state;
  const GaitState& reference;  ///< reference at the current phase
  double phase;                ///< reference phase in [0, 1)
  const float* observation;    ///< spec-v1 observation (core/control/observation.h)
  double dt;                   ///< control period, s
};

/// Flags a controller reports with its command (stored in the Sample).
enum ControlFlags : uint32_t {
  kControlAbnormal = 1u << 0,   ///< recognizer flagged the generated command
  kControlCorrected = 1u << 1,  ///< the corrector's command replaced it
};

/// Result of a controller tick.
enum class ControlStatus { kOk, kHold };

/// The wearer's own joints (paper §2.1's virtual action space): writes targets for all 30
/// joints; the controller then overrides the four exo joints. Compute never allocates/throws.
class WearerModel {
 public:
  virtual ~WearerModel() = default;
  virtual std::string_view Name() const = 0;
  virtual void Compute(const ControlInput& in, JointTargets* targets) noexcept = 0;
};

/// An exoskeleton controller: writes the targets of the four exo joints (kExoJointIndex) into
/// `targets`, which holds the wearer's targets on entry. Runs on the control thread:
/// Compute never allocates, never throws, returns kHold if it cannot produce a command.
class Controller {
 public:
  virtual ~Controller() = default;
  /// Stable name used on the CLI and in the database ("position", "admittance", ...).
  virtual std::string_view Name() const = 0;
  /// Called before a session starts (not on the control thread).
  virtual void Reset() {}
  /// A remark for the session record, written as an info event at the first tick (what this
  /// controller's configuration leaves out, e.g. a check that is off); empty for none. Any thread.
  virtual std::string_view Note() const { return {}; }
  virtual ControlStatus Compute(const ControlInput& in, JointTargets* targets,
                                uint32_t* flags) noexcept = 0;
};

/// The wearer follows the reference with PD servos (the human model until a BDMG exists).
class ReferenceWearer final : public WearerModel {
 public:
  std::string_view Name() const override { return "reference"; }
  void Compute(const ControlInput& in, JointTargets* targets) noexcept override;
};

/// The exo joints' position-control targets at this tick: `trajectory` at the reference phase
/// (the learned gait), or the reference clip's when it is null. No allocation.
void ExoTrajectoryTargets(const ExoTrajectory* trajectory, const ControlInput& in,
                          JointTargets* targets) noexcept;

/// The paper's "traditional position control": the exo joints track the learned gait (§6.2,
/// core/gait/exo_trajectory.h), or the reference clip when built without one.
class PositionController final : public Controller {
 public:
  /// `trajectory`: the learned gait; null follows the reference clip.
  explicit PositionController(std::shared_ptr<const ExoTrajectory> trajectory = nullptr)
      : trajectory_(std::move(trajectory)) {}
  std::string_view Name() const override { return "position"; }
  ControlStatus Compute(const ControlInput& in, JointTargets* targets,
                        uint32_t* flags) noexcept override;

 private:
  std::shared_ptr<const ExoTrajectory> trajectory_;
};

}  // namespace exo
