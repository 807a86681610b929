#pragma once
// Binary encoding of the nn types, shared by model files and training checkpoints. Readers
// validate shapes and throw std::runtime_error "<context>: shape mismatch: ..." (context from the
// BinaryReader, naming the file).

#include "core/nn/adam.h"
#include "core/nn/binary_io.h"
#include "core/nn/gaussian_policy.h"
#include "core/nn/mlp.h"
#include "core/nn/running_normalizer.h"

namespace exo {

/// Layer count, per layer (in, out, activation), parameter count, parameters.
void WriteMlp(BinaryWriter& out, const Mlp& mlp);
/// Reads WriteMlp's encoding; checks that layer widths chain, activations are known and the
/// parameter count matches the shapes.
Mlp ReadMlp(BinaryReader& in);

/// Size, clip, count, mean, M2 (doubles: the round trip is exact).
void WriteNormalizer(BinaryWriter& out, const RunningNormalizer& normalizer);
RunningNormalizer ReadNormalizer(BinaryReader& in);

/// Mean network followed by the log-std vector.
void WritePolicy(BinaryWriter& out, const GaussianPolicy& policy);
GaussianPolicy ReadPolicy(BinaryReader& in);

/// Options, step count and both moment vectors.
void WriteAdam(BinaryWriter& out, const Adam& adam);
Adam ReadAdam(BinaryReader& in);

/// Float vector as u64 length + values; ReadFloatVector checks the length against `expected`
/// (or accepts any length up to 2^28 when expected < 0).
void WriteFloatVector(BinaryWriter& out, const Eigen::VectorXf& v);
Eigen::VectorXf ReadFloatVector(BinaryReader& in, Eigen::Index expected, const char* what);

}  // namespace exo
