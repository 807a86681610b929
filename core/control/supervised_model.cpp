#include "core/control/supervised_model.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/nn/binary_io.h"
#include "core/nn/serialization.h"

namespace exo {
namespace {

constexpr std::string_view kKind = "supervised model file";

}  // namespace

std::string_view SupervisedModel::KindName(Kind kind) {
  switch (kind) {
    case Kind::kBalance:
      return "balance";
    case Kind::kCompliance:
      return "compliance";
    case Kind::kCorrectorResidual:
      return "corrector of Z - X (before session 11: retrain with corrector train)";
    case Kind::kCorrector:
      return "corrector";
  }
  return "invalid";
}

SupervisedModel::SupervisedModel(Kind kind, uint32_t feature_spec_version, Mlp network,
                                 RunningNormalizer normalizer, Eigen::VectorXf output_scale,
                                 std::string metadata)
    : kind_(kind),
      feature_spec_version_(feature_spec_version),
      network_(std::move(network)),
      normalizer_(std::move(normalizer)),
      output_scale_(std::move(output_scale)),
      metadata_(std::move(metadata)) {
  if (normalizer_.size() != network_.InputSize() || output_scale_.size() != network_.OutputSize()) {
    throw std::invalid_argument("SupervisedModel: network " + std::to_string(network_.InputSize()) +
                                " -> " + std::to_string(network_.OutputSize()) + ", normalizer " +
                                std::to_string(normalizer_.size()) + ", output scale " +
                                std::to_string(output_scale_.size()));
  }
}

SupervisedModel::Workspace SupervisedModel::MakeWorkspace() const {
  return Workspace{Eigen::VectorXf::Zero(InputSize()), Eigen::VectorXf::Zero(OutputSize()),
                   network_.MakeWorkspace()};
}

const Eigen::VectorXf& SupervisedModel::Predict(const float* raw_features,
                                                Workspace& workspace) const noexcept {
  normalizer_.Normalize(raw_features, workspace.normalized.data());
  const Eigen::VectorXf& y = network_.ForwardOne(workspace.normalized, workspace.mlp);
  workspace.output.array() = y.array() * output_scale_.array();
  return workspace.output;
}

Eigen::MatrixXf SupervisedModel::PredictBatch(const Eigen::Ref<const Eigen::MatrixXf>& raw_features,
                                              Mlp& network) const {
  const Eigen::MatrixXf normalized = normalizer_.Normalize(raw_features);
  Eigen::MatrixXf y = network.Forward(normalized);
  y.array().colwise() *= output_scale_.array();
  return y;
}

void SupervisedModel::Save(const std::string& path) const {
  BinaryWriter out;
  out.U32(static_cast<uint32_t>(kind_));
  out.U32(feature_spec_version_);
  out.U32(static_cast<uint32_t>(InputSize()));
  out.U32(static_cast<uint32_t>(OutputSize()));
  WriteMlp(out, network_);
  WriteNormalizer(out, normalizer_);
  WriteFloatVector(out, output_scale_);
  out.String(metadata_);
  WriteEnvelopedFile(path, kMagic, kFormatVersion, out.bytes());
}

SupervisedModel SupervisedModel::Load(const std::string& path, const Expectations& expectations) {
  const std::string payload = ReadEnvelopedFile(path, kMagic, kFormatVersion, kKind);
  BinaryReader in(payload, FileContext(kKind, path));
  const uint32_t kind = in.U32();
  if (kind != static_cast<uint32_t>(expectations.kind)) {
    const bool known = kind >= 1 && kind <= 4;
    in.Fail("kind mismatch (file " +
            (known ? std::string(KindName(static_cast<Kind>(kind))) : std::to_string(kind)) +
            ", expected " + std::string(KindName(expectations.kind)) + ")");
  }
  const uint32_t spec = in.U32();
  const uint32_t newest = expectations.feature_spec_version;
  const uint32_t oldest = expectations.oldest_feature_spec_version != 0
                              ? std::min(expectations.oldest_feature_spec_version, newest)
                              : newest;
  if (spec < oldest || spec > newest) {
    in.Fail("feature-spec mismatch (file " + std::to_string(spec) + ", code " +
            std::to_string(newest) +
            (oldest != newest ? "; loads " + std::to_string(oldest) + " to " + std::to_string(newest)
                              : std::string()) +
            "): the model was trained on a different input layout; train it again");
  }
  const auto input_size = static_cast<int>(in.U32());
  const auto output_size = static_cast<int>(in.U32());
  auto check = [&](const char* what, int found, int expected) {
    if (found != expected) {
      in.Fail(std::string("shape mismatch: ") + what + " is " + std::to_string(found) +
              ", expected " + std::to_string(expected));
    }
  };
  if (expectations.input_size >= 0) check("input size", input_size, expectations.input_size);
  if (expectations.output_size >= 0) check("output size", output_size, expectations.output_size);
  Mlp network = ReadMlp(in);
  check("network input size", network.InputSize(), input_size);
  check("network output size", network.OutputSize(), output_size);
  RunningNormalizer normalizer = ReadNormalizer(in);
  check("normalizer size", normalizer.size(), input_size);
  Eigen::VectorXf scale = ReadFloatVector(in, output_size, "output scale");
  std::string metadata = in.String(kMaxMetadata);
  in.ExpectEnd();
  return SupervisedModel(static_cast<Kind>(kind), spec, std::move(network), std::move(normalizer),
                         std::move(scale), std::move(metadata));
}

}  // namespace exo
