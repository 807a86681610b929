#include "core/control/bdmg_controller.h"

#include <cmath>

#include "core/control/observation.h"

namespace exo {

PolicyModel LoadBdmgModel(const std::string& path) {
  return PolicyModel::Load(path, {kObservationSpecVersion, static_cast<int>(kObservationSize),
                                  static_cast<int>(kActionSize), kObservationPrefixSinceSpec});
}

BdmgPolicy::BdmgPolicy(const std::string& model_path)
    : BdmgPolicy(std::make_shared<const PolicyModel>(LoadBdmgModel(model_path))) {}

BdmgPolicy::BdmgPolicy(std::shared_ptr<const PolicyModel> model)
    : model_(std::move(model)), workspace_(model_->MakeWorkspace()) {}

bool BdmgPolicy::Targets(const ControlInput& in, JointTargets* targets) noexcept {
  if (in.state.time_s != last_time_) {
    const Eigen::VectorXf& action = model_->Act(in.observation, workspace_);
    last_ok_ = action.allFinite();
    if (last_ok_) ActionToTargets(in.reference, action.data(), &last_);
    last_time_ = in.state.time_s;
  }
  if (last_ok_) *targets = last_;
  return last_ok_;
}

void BdmgWearer::Compute(const ControlInput& in, JointTargets* targets) noexcept {
  if (!policy_->Targets(in, targets)) ReferenceTargets(in.reference, targets);
}

ControlStatus BdmgController::Compute(const ControlInput& in, JointTargets* targets,
                                      uint32_t* flags) noexcept {
  *flags = 0;
  if (!policy_->Targets(in, &scratch_)) return ControlStatus::kHold;
  for (std::size_t j : kExoJointIndex) {
    targets->q[j] = scratch_.q[j];
    targets->qd[j] = scratch_.qd[j];
  }
  return ControlStatus::kOk;
}

}  // namespace exo
