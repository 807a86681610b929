#include "core/nn/serialization.h"

#include <string>
#include <vector>

namespace exo {
namespace {

constexpr uint32_t kMaxLayers = 64;
constexpr uint32_t kMaxWidth = 1u << 20;
constexpr uint64_t kMaxValues = 1ull << 28;

}  // namespace

void WriteFloatVector(BinaryWriter& out, const Eigen::VectorXf& v) {
  out.U64(static_cast<uint64_t>(v.size()));
  out.Floats(v.data(), static_cast<std::size_t>(v.size()));
}

Eigen::VectorXf ReadFloatVector(BinaryReader& in, Eigen::Index expected, const char* what) {
  const uint64_t n = in.U64();
  if ((expected >= 0 && n != static_cast<uint64_t>(expected)) || n > kMaxValues) {
    in.Fail(std::string("shape mismatch: ") + what + " has " + std::to_string(n) +
            " values, expected " + (expected >= 0 ? std::to_string(expected) : "at most 2^28"));
  }
  Eigen::VectorXf v(static_cast<Eigen::Index>(n));
  in.Floats(v.data(), n);
  return v;
}

void WriteMlp(BinaryWriter& out, const Mlp& mlp) {
  out.U32(static_cast<uint32_t>(mlp.NumLayers()));
  for (int i = 0; i < mlp.NumLayers(); ++i) {
    out.U32(static_cast<uint32_t>(mlp.layer(i).in));
    out.U32(static_cast<uint32_t>(mlp.layer(i).out));
    out.U32(static_cast<uint32_t>(mlp.layer(i).activation));
  }
  WriteFloatVector(out, mlp.Parameters());
}

Mlp ReadMlp(BinaryReader& in) {
  const uint32_t layers = in.U32();
  if (layers == 0 || layers > kMaxLayers) {
    in.Fail("shape mismatch: " + std::to_string(layers) + " layers, expected 1.." +
            std::to_string(kMaxLayers));
  }
  int input_size = 0;
  std::vector<int> sizes;
  std::vector<Activation> activations;
  for (uint32_t i = 0; i < layers; ++i) {
    const uint32_t layer_in = in.U32();
    const uint32_t layer_out = in.U32();
    const uint32_t activation = in.U32();
    if (layer_in == 0 || layer_in > kMaxWidth || layer_out == 0 || layer_out > kMaxWidth) {
      in.Fail("shape mismatch: layer " + std::to_string(i) + " is " + std::to_string(layer_in) +
              " -> " + std::to_string(layer_out) + ", widths must be 1.." +
              std::to_string(kMaxWidth));
    }
    if (i == 0) {
      input_size = static_cast<int>(layer_in);
    } else if (static_cast<int>(layer_in) != sizes.back()) {
      in.Fail("shape mismatch: layer " + std::to_string(i) + " takes " + std::to_string(layer_in) +
              " inputs, the previous layer gives " + std::to_string(sizes.back()));
    }
    if (!IsValidActivation(activation)) {
      in.Fail("shape mismatch: layer " + std::to_string(i) + " has unknown activation " +
              std::to_string(activation));
    }
    sizes.push_back(static_cast<int>(layer_out));
    activations.push_back(static_cast<Activation>(activation));
  }
  Mlp mlp(input_size, sizes, activations);
  mlp.SetParameters(ReadFloatVector(in, mlp.NumParameters(), "network parameters"));
  return mlp;
}

void WriteNormalizer(BinaryWriter& out, const RunningNormalizer& normalizer) {
  out.U32(static_cast<uint32_t>(normalizer.size()));
  out.F32(normalizer.clip());
  out.F64(normalizer.count());
  out.Doubles(normalizer.mean().data(), static_cast<std::size_t>(normalizer.size()));
  out.Doubles(normalizer.sum_squared_deviations().data(),
              static_cast<std::size_t>(normalizer.size()));
}

RunningNormalizer ReadNormalizer(BinaryReader& in) {
  const uint32_t size = in.U32();
  const float clip = in.F32();
  const double count = in.F64();
  if (size > kMaxWidth || !(clip > 0)) {
    in.Fail("shape mismatch: normalizer of size " + std::to_string(size) + " with clip " +
            std::to_string(clip) + ", expected size <= " + std::to_string(kMaxWidth) +
            " and clip > 0");
  }
  Eigen::VectorXd mean(size);
  Eigen::VectorXd m2(size);
  in.Doubles(mean.data(), size);
  in.Doubles(m2.data(), size);
  RunningNormalizer normalizer(static_cast<int>(size), clip);
  try {
    normalizer.SetState(count, mean, m2);
  } catch (const std::invalid_argument& e) {
    in.Fail(std::string("invalid normalizer statistics: ") + e.what());
  }
  return normalizer;
}

void WritePolicy(BinaryWriter& out, const GaussianPolicy& policy) {
  WriteMlp(out, policy.mean_network());
  WriteFloatVector(out, policy.log_std());
}

GaussianPolicy ReadPolicy(BinaryReader& in) {
  Mlp mean = ReadMlp(in);
  Eigen::VectorXf log_std = ReadFloatVector(in, mean.OutputSize(), "policy log-std");
  return GaussianPolicy(std::move(mean), std::move(log_std));
}

void WriteAdam(BinaryWriter& out, const Adam& adam) {
  out.F32(adam.options().learning_rate);
  out.F32(adam.options().beta1);
  out.F32(adam.options().beta2);
  out.F32(adam.options().epsilon);
  out.I64(adam.step_count());
  WriteFloatVector(out, adam.first_moment());
  WriteFloatVector(out, adam.second_moment());
}

Adam ReadAdam(BinaryReader& in) {
  Adam::Options options;
  options.learning_rate = in.F32();
  options.beta1 = in.F32();
  options.beta2 = in.F32();
  options.epsilon = in.F32();
  const int64_t t = in.I64();
  Eigen::VectorXf m = ReadFloatVector(in, -1, "Adam first moment");
  Eigen::VectorXf v = ReadFloatVector(in, m.size(), "Adam second moment");
  try {
    Adam adam(m.size(), options);
    adam.SetState(t, m, v);
    return adam;
  } catch (const std::invalid_argument& e) {
    in.Fail(std::string("invalid optimiser state: ") + e.what());
  }
}

}  // namespace exo
