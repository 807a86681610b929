#pragma once
// Builds controllers and the wearer model by name: the one place that knows every controller.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/control/bdmg_controller.h"
#include "core/control/controller.h"

namespace exo::app {

/// Names accepted by --controller.
const std::vector<std::string>& ControllerNames();

/// Path of the shipped BDMG policy (models/bdmg/bdmg.policy).
std::string DefaultBdmgModelPath();

/// A controller with its wearer model.
struct ControllerSet {
  std::shared_ptr<BdmgPolicy> policy;  ///< null when no BDMG is used
  std::unique_ptr<WearerModel> wearer;
  std::unique_ptr<Controller> controller;
};

/// What the wearer's own 26 joints follow. "auto" = kBdmg: the BDMG's virtual action space
/// (§2.1), the model of the wearer's balance response, under every controller, so that only the
/// four exoskeleton joints differ between controllers (issue 2 §5). kReference (PD tracking of
/// the reference) runs position and admittance control without a BDMG model file.
enum class WearerChoice { kAuto, kReference, kBdmg };

/// What position and admittance control follow: the learned gait (§6.2, the BDMG's own
/// phase-averaged walk, resources/gait/learned_exo_gait.json) or the reference clip.
enum class TrajectoryChoice { kLearned, kClip };

/// "learned" or "clip"; throws std::invalid_argument naming the value otherwise.
TrajectoryChoice ParseTrajectoryChoice(const std::string& name);

/// Accuracy points (as a share) a prediction network must beat its majority class by, on its own
/// held-out set, to drive corrections.
inline constexpr double kInformativeMargin = 0.005;

/// If a prediction network's held-out figures (its `metadata` JSON's "test": tp, fp, tn, fn)
/// are no better than always answering its majority class, the session-record note that its
/// `what` check is off; otherwise (or without figures) nothing. The optimal controller then
/// leaves that check out: a balance network trained where b is almost always 0 calls every
/// command imbalanced, and flagging on it would replace every BDMG command
/// (models/recognizer/MODEL_CARD.md).
std::optional<std::string> UninformativeNote(const std::string& metadata, const std::string& what);

/// Builds `name` ("position", "bdmg", ...). `model_path` overrides the BDMG model. Throws
/// std::invalid_argument for an unknown name (listing the known ones) and std::runtime_error
/// when a needed model file is missing or invalid. `yield_on_overload`: OptimalGaitOptions's,
/// for "optimal" only. `trajectory`: what "position" and "admittance" follow; the learned gait
/// file missing or invalid is a std::runtime_error naming it.
ControllerSet MakeControllers(const std::string& name, const std::optional<std::string>& model_path,
                              WearerChoice wearer = WearerChoice::kAuto, bool yield_on_overload = false,
                              TrajectoryChoice trajectory = TrajectoryChoice::kLearned);

}  // namespace exo::app
