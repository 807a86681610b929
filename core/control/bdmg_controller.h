#pragma once
// The balance-directed motion generator (paper §2) as a controller and as the wearer model.

#include <memory>
#include <string>

#include "core/control/controller.h"
#include "core/nn/model_file.h"

namespace exo {

/// Loads a BDMG model file for this code's observation and action spec; a file of an older
/// spec that the current one only appends to is widened and acts as before (observation.h).
/// Throws std::runtime_error naming the file and what does not fit. Allocates.
PolicyModel LoadBdmgModel(const std::string& path);

/// Evaluates a trained BDMG policy once per tick (deterministic: the Gaussian's mean) and
/// keeps the resulting 30-joint targets, so that the wearer model and the controller share one
/// forward pass. Construct off the control thread (allocates its workspace).
class BdmgPolicy {
 public:
  /// Loads a model file (LoadBdmgModel).
  explicit BdmgPolicy(const std::string& model_path);
  explicit BdmgPolicy(std::shared_ptr<const PolicyModel> model);
  /// Targets for this tick; evaluates the policy if `in.state.time_s` differs from the last
  /// call's. Returns false if the policy's output is not finite (targets left untouched).
  bool Targets(const ControlInput& in, JointTargets* targets) noexcept;
  const PolicyModel& Model() const { return *model_; }

 private:
  std::shared_ptr<const PolicyModel> model_;
  PolicyModel::Workspace workspace_;
  JointTargets last_;
  double last_time_ = -1;
  bool last_ok_ = false;
};

/// The wearer's joints follow the BDMG's outputs (its virtual action space).
class BdmgWearer final : public WearerModel {
 public:
  explicit BdmgWearer(std::shared_ptr<BdmgPolicy> policy) : policy_(std::move(policy)) {}
  std::string_view Name() const override { return "bdmg"; }
  /// Falls back to the reference if the policy output is not finite.
  void Compute(const ControlInput& in, JointTargets* targets) noexcept override;

 private:
  std::shared_ptr<BdmgPolicy> policy_;
};

/// The BDMG drives the exo joints. A non-finite policy output holds (kHold).
class BdmgController final : public Controller {
 public:
  explicit BdmgController(std::shared_ptr<BdmgPolicy> policy) : policy_(std::move(policy)) {}
  std::string_view Name() const override { return "bdmg"; }
  ControlStatus Compute(const ControlInput& in, JointTargets* targets,
                        uint32_t* flags) noexcept override;

 private:
  std::shared_ptr<BdmgPolicy> policy_;
  JointTargets scratch_;
};

}  // namespace exo
