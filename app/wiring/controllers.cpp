#include "app/wiring/controllers.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/control/admittance_controller.h"
#include "core/control/optimal_gait_controller.h"
#include "core/install/data_dirs.h"
#include "core/sim/mujoco_handles.h"

namespace exo::app {

const std::vector<std::string>& ControllerNames() {
  static const std::vector<std::string> names = {"position", "admittance", "bdmg", "optimal"};
  return names;
}

std::string DefaultBdmgModelPath() { return exo::ModelsDir() + "/bdmg/bdmg.policy"; }

TrajectoryChoice ParseTrajectoryChoice(const std::string& name) {
  if (name == "learned") return TrajectoryChoice::kLearned;
  if (name == "clip") return TrajectoryChoice::kClip;
  throw std::invalid_argument("unknown trajectory '" + name + "'; known: learned, clip");
}

std::optional<std::string> UninformativeNote(const std::string& metadata, const std::string& what) {
  nlohmann::json test;
  try {
    test = nlohmann::json::parse(metadata).at("test");
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;  // no held-out figures recorded: nothing to judge by
  }
  const double tp = test.value("tp", 0.0), fp = test.value("fp", 0.0), tn = test.value("tn", 0.0),
               fn = test.value("fn", 0.0), n = tp + fp + tn + fn;
  if (n <= 0) return std::nullopt;
  const double accuracy = (tp + tn) / n, majority = std::max(tp + fn, tn + fp) / n;
  if (accuracy > majority + kInformativeMargin) return std::nullopt;
  char text[96];
  std::snprintf(text, sizeof text, "%s check off: held-out accuracy %.2f%%, majority class %.2f%%",
                what.c_str(), 100 * accuracy, 100 * majority);
  return std::string(text);
}

namespace {

// the optimal gait controller's networks: models/recognizer/{balance,compliance}.model and
// models/corrector/corrector.model (exobalance-lab recognizer train / corrector train)
std::unique_ptr<Controller> MakeOptimalController(std::shared_ptr<BdmgPolicy> policy, bool yield_on_overload) {
  const std::string dir = exo::ModelsDir();
  const auto load = [](const std::string& path, SupervisedModel::Kind kind, const char* how) {
    if (!std::filesystem::exists(path)) {
      throw std::runtime_error("controller 'optimal' needs '" + path + "', which does not exist (" + how + ")");
    }
    return LoadRecognizerModel(path, kind);
  };
  auto balance = load(dir + "/recognizer/balance.model", SupervisedModel::Kind::kBalance,
                      "exobalance-lab recognizer train");
  auto compliance = load(dir + "/recognizer/compliance.model", SupervisedModel::Kind::kCompliance,
                         "exobalance-lab recognizer train");
  auto corrector = load(dir + "/corrector/corrector.model", SupervisedModel::Kind::kCorrector,
                        "exobalance-lab corrector train");
  auto gait = std::make_shared<const ReferenceGait>(ReferenceGait::LoadDeepMimic(DefaultGaitPath()));
  OptimalGaitOptions options;
  options.yield_on_overload = yield_on_overload;
  if (auto note = UninformativeNote(balance->metadata(), "balance")) {
    options.balance_threshold = 0;
    options.note = *note;
  }
  return std::make_unique<OptimalGaitController>(std::move(policy), std::move(gait), std::move(balance),
                                                 std::move(compliance), std::move(corrector), options);
}

}  // namespace

ControllerSet MakeControllers(const std::string& name, const std::optional<std::string>& model_path,
                              WearerChoice wearer, bool yield_on_overload, TrajectoryChoice trajectory) {
  bool known = false;
  std::string list;
  for (const auto& n : ControllerNames()) {
    known |= n == name;
    list += (list.empty() ? "" : ", ") + n;
  }
  if (!known) throw std::invalid_argument("unknown controller '" + name + "'; known: " + list);

  const std::string path = model_path.value_or(DefaultBdmgModelPath());
  const bool needs_policy =
      (name != "position" && name != "admittance") || wearer != WearerChoice::kReference;
  ControllerSet set;
  if (needs_policy) {
    if (!std::filesystem::exists(path)) {
      throw std::runtime_error("controller '" + name + "' needs a BDMG model; '" + path +
                               "' does not exist (train one with 'exobalance-lab train', pass --model, or run position or "
                               "admittance control with --wearer reference)");
    }
    set.policy = std::make_shared<BdmgPolicy>(path);
  }
  if (set.policy && wearer != WearerChoice::kReference) {
    set.wearer = std::make_unique<BdmgWearer>(set.policy);
  } else {
    set.wearer = std::make_unique<ReferenceWearer>();
  }
  std::shared_ptr<const ExoTrajectory> learned;
  if ((name == "position" || name == "admittance") && trajectory == TrajectoryChoice::kLearned) {
    learned = std::make_shared<const ExoTrajectory>(ExoTrajectory::Load(DefaultLearnedGaitPath()));
  }
  if (name == "position") {
    set.controller = std::make_unique<PositionController>(learned);
  } else if (name == "admittance") {
    set.controller = std::make_unique<AdmittanceController>(AdmittanceParams{}, learned);
  } else if (name == "bdmg") {
    set.controller = std::make_unique<BdmgController>(set.policy);
  } else if (name == "optimal") {
    set.controller = MakeOptimalController(set.policy, yield_on_overload);
  }
  return set;
}

}  // namespace exo::app
