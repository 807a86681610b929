#include "core/nn/model_file.h"

#include <stdexcept>
#include <string>
#include <utility>

#include "core/nn/binary_io.h"
#include "core/nn/serialization.h"

namespace exo {
namespace {

constexpr std::string_view kKind = "policy model file";

}  // namespace

PolicyModel::PolicyModel(uint32_t observation_spec_version, GaussianPolicy policy,
                         RunningNormalizer normalizer, std::optional<ValueNetwork> value)
    : observation_spec_version_(observation_spec_version),
      policy_(std::move(policy)),
      normalizer_(std::move(normalizer)),
      value_(std::move(value)) {
  if (normalizer_.size() != policy_.ObservationSize() ||
      (value_ && value_->ObservationSize() != policy_.ObservationSize())) {
    throw std::invalid_argument(
        "PolicyModel: policy takes " + std::to_string(policy_.ObservationSize()) +
        " observations, normalizer has " + std::to_string(normalizer_.size()) +
        (value_ ? ", value network takes " + std::to_string(value_->ObservationSize()) : ""));
  }
}

PolicyModel PolicyModel::WithExtraObservations(int extra, uint32_t observation_spec_version) const {
  std::optional<ValueNetwork> value;
  if (value_) value.emplace(value_->network().WithExtraInputs(extra));
  return PolicyModel(observation_spec_version,
                     GaussianPolicy(policy_.mean_network().WithExtraInputs(extra), policy_.log_std()),
                     normalizer_.WithExtraFeatures(extra), std::move(value));
}

PolicyModel::Workspace PolicyModel::MakeWorkspace() const {
  return Workspace{Eigen::VectorXf::Zero(ObservationSize()), policy_.MakeWorkspace()};
}

const Eigen::VectorXf& PolicyModel::Act(const float* raw_observation, Workspace& workspace) const {
  normalizer_.Normalize(raw_observation, workspace.normalized.data());
  return policy_.Act(workspace.normalized, workspace.mlp);
}

void PolicyModel::Save(const std::string& path) const {
  BinaryWriter out;
  out.U32(observation_spec_version_);
  out.U32(static_cast<uint32_t>(ObservationSize()));
  out.U32(static_cast<uint32_t>(ActionSize()));
  WritePolicy(out, policy_);
  WriteNormalizer(out, normalizer_);
  out.U8(value_ ? 1 : 0);
  if (value_) {
    WriteMlp(out, value_->network());
  }
  WriteEnvelopedFile(path, kMagic, kFormatVersion, out.bytes());
}

PolicyModel PolicyModel::Load(const std::string& path, const Expectations& expectations) {
  const std::string payload = ReadEnvelopedFile(path, kMagic, kFormatVersion, kKind);
  BinaryReader in(payload, FileContext(kKind, path));
  const uint32_t spec = in.U32();
  const auto observation_size = static_cast<int>(in.U32());
  const auto action_size = static_cast<int>(in.U32());
  const bool widen = expectations.widen_from_spec > 0 && spec >= expectations.widen_from_spec &&
                     spec < expectations.observation_spec_version &&
                     observation_size < expectations.observation_size;
  if (spec != expectations.observation_spec_version && !widen) {
    in.Fail("observation-spec mismatch (file " + std::to_string(spec) + ", code " +
            std::to_string(expectations.observation_spec_version) +
            "): the model was trained on a different observation layout");
  }
  auto check = [&](const char* what, int found, int expected) {
    if (found != expected) {
      in.Fail(std::string("shape mismatch: ") + what + " is " + std::to_string(found) +
              ", expected " + std::to_string(expected));
    }
  };
  if (expectations.observation_size >= 0 && !widen) {
    check("observation size", observation_size, expectations.observation_size);
  }
  if (expectations.action_size >= 0) {
    check("action size", action_size, expectations.action_size);
  }
  GaussianPolicy policy = ReadPolicy(in);
  check("policy input size", policy.ObservationSize(), observation_size);
  check("policy output size", policy.ActionSize(), action_size);
  RunningNormalizer normalizer = ReadNormalizer(in);
  check("normalizer size", normalizer.size(), observation_size);
  std::optional<ValueNetwork> value;
  const uint8_t has_value = in.U8();
  if (has_value > 1) {
    in.Fail("invalid value-network flag " + std::to_string(has_value));
  }
  if (has_value == 1) {
    Mlp net = ReadMlp(in);
    check("value network input size", net.InputSize(), observation_size);
    check("value network output size", net.OutputSize(), 1);
    value.emplace(std::move(net));
  }
  in.ExpectEnd();
  PolicyModel model(spec, std::move(policy), std::move(normalizer), std::move(value));
  if (widen) {
    return model.WithExtraObservations(expectations.observation_size - observation_size,
                                       expectations.observation_spec_version);
  }
  return model;
}

}  // namespace exo
