#pragma once
// A trained supervised network as one versioned file: the recognizer's balance and compliance
// prediction networks (paper §3, Tables 4-5) and the abnormal command corrector (§4.2, Table 7).
//
// File: the envelope of core/nn/binary_io.h with magic "EXOSUPRV" and format version
// SupervisedModel::kFormatVersion; payload = kind (u32), feature-spec version (u32, see
// core/control/recognizer_input.h), input size (u32), output size (u32), network (layer shapes
// + activations + parameters), input normalizer (count, mean, M2, clip), output scale (u64 n +
// n floats), metadata (u32 length + UTF-8 JSON text: how it was trained, the split, figures).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/nn/mlp.h"
#include "core/nn/running_normalizer.h"

namespace exo {

/// A normalised-input MLP: y = scale ⊙ net((x − mean) / std, clipped). Threads: const members
/// from any thread, each caller with its own Workspace.
class SupervisedModel {
 public:
  /// File magic, 8 bytes.
  static constexpr std::string_view kMagic = "EXOSUPRV";
  /// Format version written by Save and the only one Load accepts.
  static constexpr uint32_t kFormatVersion = 1;
  /// Largest metadata text, bytes.
  static constexpr std::size_t kMaxMetadata = 1 << 20;

  /// What the network is. Stored in files: never renumber.
  enum class Kind : uint32_t {
    kBalance = 1,     ///< 2 logits: [imbalance (g = 0), balance (g = 1)] at the next step
    kCompliance = 2,  ///< 1 output: |F| at the next step, N (after the output scale)
    /// Retired (no longer loaded; docs/decisions/command-corrector.md): 4 outputs Z − X, rad.
    kCorrectorResidual = 3,
    /// 4 outputs: how far the corrected command Z lies from the BDMG command X towards the
    /// reference's extreme point Y, per joint (0 = X, 1 = Y; clamped to [0, 1] at run time).
    kCorrector = 4,
  };
  /// "balance", "compliance", "corrector".
  static std::string_view KindName(Kind kind);

  /// What the loading code requires of a file.
  struct Expectations {
    Kind kind = Kind::kBalance;
    uint32_t feature_spec_version = 0;
    int input_size = -1;   ///< or -1 for any
    int output_size = -1;  ///< or -1 for any
    /// Files of spec versions from this one to feature_spec_version load (their vector of this
    /// kind is the code's); 0: only feature_spec_version.
    uint32_t oldest_feature_spec_version = 0;
  };

  /// Buffers for Predict (one per calling thread; allocate outside the real-time tick).
  struct Workspace {
    Eigen::VectorXf normalized;
    Eigen::VectorXf output;
    Mlp::Workspace mlp;
  };

  /// Bundles the parts. Throws std::invalid_argument if the normalizer's size differs from the
  /// network's input size or the output scale's from its output size.
  SupervisedModel(Kind kind, uint32_t feature_spec_version, Mlp network,
                  RunningNormalizer normalizer, Eigen::VectorXf output_scale,
                  std::string metadata = "{}");

  Kind kind() const { return kind_; }
  uint32_t feature_spec_version() const { return feature_spec_version_; }
  int InputSize() const { return network_.InputSize(); }
  int OutputSize() const { return network_.OutputSize(); }
  const Mlp& network() const { return network_; }
  const RunningNormalizer& normalizer() const { return normalizer_; }
  const Eigen::VectorXf& output_scale() const { return output_scale_; }
  /// JSON text recorded at training time.
  const std::string& metadata() const { return metadata_; }
  void set_metadata(std::string metadata) { metadata_ = std::move(metadata); }

  /// Workspace sized for this model (allocates).
  Workspace MakeWorkspace() const;
  /// Output for one raw feature vector of InputSize() floats (normalised into the workspace).
  /// Never allocates, never throws. Returns OutputSize() values inside `workspace`.
  const Eigen::VectorXf& Predict(const float* raw_features, Workspace& workspace) const noexcept;
  /// Outputs for a batch of raw features (InputSize() x N), OutputSize() x N. Uses `network`,
  /// a copy of network() owned by the caller (Mlp's batch pass keeps a cache). Allocates.
  Eigen::MatrixXf PredictBatch(const Eigen::Ref<const Eigen::MatrixXf>& raw_features,
                               Mlp& network) const;

  /// Writes the file atomically (temp file + rename). Throws std::runtime_error.
  void Save(const std::string& path) const;
  /// Reads a file. Throws std::runtime_error "supervised model file '<path>': <what>" with what =
  /// not found, truncated, bad magic, wrong format version, checksum mismatch, kind mismatch
  /// (file X, expected Y), feature-spec mismatch (file X, code Y; loads A to B) or shape mismatch (...).
  static SupervisedModel Load(const std::string& path, const Expectations& expectations);

 private:
  Kind kind_ = Kind::kBalance;
  uint32_t feature_spec_version_ = 0;
  Mlp network_;
  RunningNormalizer normalizer_;
  Eigen::VectorXf output_scale_;
  std::string metadata_;
};

}  // namespace exo
