#include "core/control/optimal_gait_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace exo {
namespace {

using Kind = SupervisedModel::Kind;

int OutputsOf(Kind kind) { return kind == Kind::kBalance ? 2 : kind == Kind::kCompliance ? 1 : 4; }
int InputsOf(Kind kind) {
  return kind == Kind::kBalance      ? kBalanceFeatureCount
         : kind == Kind::kCompliance ? kComplianceFeatureCount
                                     : kCorrectorFeatureCount;
}

// the first spec version with this code's vector of `kind` (core/control/recognizer_input.h)
uint32_t SpecSince(Kind kind) {
  return kind == Kind::kBalance      ? kBalanceSpecSince
         : kind == Kind::kCompliance ? kComplianceSpecSince
                                     : kCorrectorSpecSince;
}

const std::shared_ptr<const SupervisedModel>& Require(
    const std::shared_ptr<const SupervisedModel>& model, Kind kind) {
  const std::string name(SupervisedModel::KindName(kind));
  if (!model) throw std::invalid_argument("optimal gait controller: no " + name + " model");
  if (model->kind() != kind || model->InputSize() != InputsOf(kind) ||
      model->OutputSize() != OutputsOf(kind) ||
      model->feature_spec_version() < SpecSince(kind) ||
      model->feature_spec_version() > kRecognizerSpecVersion) {
    throw std::invalid_argument(
        "optimal gait controller: the " + name + " model is a " +
        std::string(SupervisedModel::KindName(model->kind())) + " network " +
        std::to_string(model->InputSize()) + " -> " + std::to_string(model->OutputSize()) +
        " of spec " + std::to_string(model->feature_spec_version()) + ", expected " +
        std::to_string(InputsOf(kind)) + " -> " + std::to_string(OutputsOf(kind)) + " of spec " +
        std::to_string(SpecSince(kind)) + " to " + std::to_string(kRecognizerSpecVersion));
  }
  return model;
}

// ForceLeg and ExoJoint list the segments and their joints in the same order
static_assert(static_cast<int>(ForceLeg::kRightThigh) == static_cast<int>(ExoJoint::kRightHip) &&
              static_cast<int>(ForceLeg::kLeftThigh) == static_cast<int>(ExoJoint::kLeftHip) &&
              static_cast<int>(ForceLeg::kRightShank) == static_cast<int>(ExoJoint::kRightKnee) &&
              static_cast<int>(ForceLeg::kLeftShank) == static_cast<int>(ExoJoint::kLeftKnee));

// The loaded joint's angle at the wearer's aim (rad): the strap pulls the segment centre,
// x = -r sin(theta) in the joint frame, by F_x / k towards it (§5.2).
double AimAngle(const RobotState& s) {
  const bool thigh = s.force_leg == ForceLeg::kRightThigh || s.force_leg == ForceLeg::kLeftThigh;
  const double r = thigh ? kThighCentreRadiusM : kShankCentreRadiusM;
  const double q = s.q[kExoJointIndex[static_cast<std::size_t>(s.force_leg)]];
  const double x = -r * std::sin(q) + s.force_local.x() / kStrapStiffnessNPerM;
  return -std::asin(std::clamp(x / r, -1.0, 1.0));
}

// The velocity target of a corrected joint. Z lies on the segment from the BDMG's command X to
// the reference's extreme point Y; its velocity target lies at the same fraction between theirs.
// Keeping the BDMG's velocity instead (before session 10) fed its motion forward through the
// drive's kd (0.1 s × kp, so 1 rad/s is worth 0.1 rad of position) and undid the correction.
double CorrectedVelocity(double x, double y, double z, double qd_x, double qd_y) {
  const double alpha = y != x ? (z - x) / (y - x) : 0.0;
  return qd_x + alpha * (qd_y - qd_x);
}

}  // namespace

std::shared_ptr<const SupervisedModel> LoadRecognizerModel(const std::string& path, Kind kind) {
  return std::make_shared<const SupervisedModel>(
      SupervisedModel::Load(path, {kind, kRecognizerSpecVersion, InputsOf(kind), OutputsOf(kind),
                                   SpecSince(kind)}));
}

AbnormalCommandRecognizer::AbnormalCommandRecognizer(
    std::shared_ptr<const SupervisedModel> balance,
    std::shared_ptr<const SupervisedModel> compliance, double balance_threshold)
    : balance_(Require(balance, Kind::kBalance)),
      compliance_(Require(compliance, Kind::kCompliance)),
      balance_ws_(balance_->MakeWorkspace()),
      compliance_ws_(compliance_->MakeWorkspace()),
      balance_threshold_(balance_threshold) {
  if (!(balance_threshold >= 0)) {
    throw std::invalid_argument("recognizer balance threshold " +
                                std::to_string(balance_threshold) + " must be >= 0");
  }
}

RecognizerVerdict AbnormalCommandRecognizer::Assess(const RecognizerInput& input) noexcept {
  RecognizerVerdict v;
  BalanceFeatures(input, balance_in_.data());
  const Eigen::VectorXf& logits = balance_->Predict(balance_in_.data(), balance_ws_);
  // softmax of two logits: P(balanced) = 1 / (1 + exp(l0 - l1))
  v.p_balanced = 1.0 / (1.0 + std::exp(static_cast<double>(logits[0]) - logits[1]));
  ComplianceFeatures(input, compliance_in_.data());
  v.force_next_n = compliance_->Predict(compliance_in_.data(), compliance_ws_)[0];
  v.finite = std::isfinite(v.p_balanced) && std::isfinite(v.force_next_n);
  v.imbalance = v.p_balanced < balance_threshold_;
  v.overload = PredictedOverload(v.force_next_n, input.force_leg);
  return v;
}

AbnormalCommandCorrector::AbnormalCommandCorrector(std::shared_ptr<const SupervisedModel> corrector)
    : corrector_(Require(corrector, Kind::kCorrector)), ws_(corrector_->MakeWorkspace()) {}

bool AbnormalCommandCorrector::Correct(const RecognizerInput& input,
                                       std::array<double, kExoJointCount>* z) noexcept {
  CorrectorFeatures(input, in_.data());
  const Eigen::VectorXf& delta = corrector_->Predict(in_.data(), ws_);
  if (!delta.allFinite()) return false;
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    const double x = input.command[e], y = input.nearest[e];
    const double share =
        std::clamp(static_cast<double>(delta[static_cast<Eigen::Index>(e)]), 0.0, 1.0);
    (*z)[e] = x + share * (y - x);
  }
  return true;
}

OptimalGaitController::OptimalGaitController(std::shared_ptr<BdmgPolicy> policy,
                                             std::shared_ptr<const ReferenceGait> gait,
                                             std::shared_ptr<const SupervisedModel> balance,
                                             std::shared_ptr<const SupervisedModel> compliance,
                                             std::shared_ptr<const SupervisedModel> corrector,
                                             OptimalGaitOptions options)
    : policy_(std::move(policy)),
      gait_(std::move(gait)),
      recognizer_(std::move(balance), std::move(compliance), options.balance_threshold),
      corrector_(std::move(corrector)),
      note_(std::move(options.note)),
      yield_on_overload_(options.yield_on_overload) {
  if (!policy_) throw std::invalid_argument("optimal gait controller: no BDMG policy");
  if (!gait_) throw std::invalid_argument("optimal gait controller: no reference gait");
}

ControlStatus OptimalGaitController::Compute(const ControlInput& in, JointTargets* targets,
                                             uint32_t* flags) noexcept {
  *flags = 0;
  verdict_ = RecognizerVerdict{};
  if (!policy_->Targets(in, &scratch_)) return ControlStatus::kHold;
  std::array<double, kExoJointCount> x;
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    const std::size_t j = kExoJointIndex[e];
    x[e] = scratch_.q[j];
    if (!std::isfinite(x[e]) || !std::isfinite(scratch_.qd[j])) return ControlStatus::kHold;
    targets->q[j] = x[e];
    targets->qd[j] = scratch_.qd[j];
  }
  FillRecognizerInput(in.state, x, *gait_, &input_);
  verdict_ = recognizer_.Assess(input_);
  if (!verdict_.Abnormal()) return ControlStatus::kOk;
  *flags |= kControlAbnormal;
  if (corrector_.Correct(input_, &z_)) {
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      const std::size_t j = kExoJointIndex[e];
      targets->q[j] = z_[e];
      targets->qd[j] = CorrectedVelocity(x[e], input_.nearest[e], z_[e], targets->qd[j],
                                         input_.nearest_qd[e]);
    }
    *flags |= kControlCorrected;
  }
  if (yield_on_overload_ && verdict_.overload && in.state.force_leg != ForceLeg::kNone) {
    const double aim = AimAngle(in.state);
    if (std::isfinite(aim)) {
      const std::size_t j = kExoJointIndex[static_cast<std::size_t>(in.state.force_leg)];
      targets->q[j] = aim;
      targets->qd[j] = 0;
      *flags |= kControlCorrected;
    }
  }
  return ControlStatus::kOk;
}

}  // namespace exo
