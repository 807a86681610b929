#pragma once
// The deployable policy: a versioned binary file with the policy network, its log-std, the
// observation normalizer and optionally the value network (what a controller loads).
//
// File: the envelope of core/nn/binary_io.h with magic "EXOPOLCY" and format version
// PolicyModel::kFormatVersion; payload = observation-spec version (u32), observation size (u32),
// action size (u32), policy (layer shapes + activations + parameters, log-std), normalizer
// (count, mean, M2, clip), has-value flag (u8) [+ value network].

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

#include "core/nn/gaussian_policy.h"
#include "core/nn/mlp.h"
#include "core/nn/running_normalizer.h"

namespace exo {

/// Policy + normalizer (+ value network): the unit a controller loads and TRPO exports.
/// Threads: const members from any thread, each caller with its own Workspace.
class PolicyModel {
 public:
  /// File magic, 8 bytes.
  static constexpr std::string_view kMagic = "EXOPOLCY";
  /// Format version written by Save and the only one Load accepts.
  static constexpr uint32_t kFormatVersion = 1;

  /// What the loading code requires of a file.
  struct Expectations {
    /// Version of the observation layout the code builds (compared with the file's).
    uint32_t observation_spec_version = 0;
    int observation_size = -1;  ///< required observation size, or -1 for any
    int action_size = -1;       ///< required action size, or -1 for any
    /// Oldest spec version whose observation is a prefix of the code's (specs that only
    /// append, core/control/observation.h); 0: the file's spec must equal the code's. A file
    /// of a spec in [widen_from_spec, observation_spec_version) with fewer observations is
    /// widened on load (WithExtraObservations) and then acts exactly as before.
    uint32_t widen_from_spec = 0;
  };

  /// Buffers for Act (one per calling thread; allocate outside the real-time tick).
  struct Workspace {
    Eigen::VectorXf normalized;
    Mlp::Workspace mlp;
  };

  /// Bundles the parts. Throws std::invalid_argument if the normalizer's or the value
  /// network's size differs from the policy's observation size.
  PolicyModel(uint32_t observation_spec_version, GaussianPolicy policy,
              RunningNormalizer normalizer, std::optional<ValueNetwork> value = std::nullopt);

  uint32_t observation_spec_version() const { return observation_spec_version_; }
  int ObservationSize() const { return policy_.ObservationSize(); }
  int ActionSize() const { return policy_.ActionSize(); }
  const GaussianPolicy& policy() const { return policy_; }
  const RunningNormalizer& normalizer() const { return normalizer_; }
  const std::optional<ValueNetwork>& value() const { return value_; }

  /// This model for a newer, appended observation spec: `extra` inputs after the old ones,
  /// with zero first-layer weights (policy and value network) and unit-variance normalizer
  /// entries, so its actions and values do not depend on them until training changes the
  /// weights. Allocates; any thread.
  PolicyModel WithExtraObservations(int extra, uint32_t observation_spec_version) const;

  /// Workspace sized for this model (allocates).
  Workspace MakeWorkspace() const;
  /// Deterministic action (policy mean) for a raw observation of ObservationSize() floats:
  /// normalises into the workspace, runs the policy. Never allocates, never throws; real-time
  /// safe. Returns ActionSize() values inside `workspace`.
  const Eigen::VectorXf& Act(const float* raw_observation, Workspace& workspace) const;

  /// Writes the model file atomically (temp file + rename). Throws std::runtime_error.
  void Save(const std::string& path) const;
  /// Reads a model file. Throws std::runtime_error "policy model file '<path>': <what>" with
  /// what = not found, truncated (expected N bytes, got M), bad magic, wrong format version
  /// (found X, supported Y), checksum mismatch, observation-spec mismatch (file X, code Y) or
  /// shape mismatch (...). A file of an older appended spec is widened (Expectations).
  static PolicyModel Load(const std::string& path, const Expectations& expectations);

 private:
  uint32_t observation_spec_version_ = 0;
  GaussianPolicy policy_;
  RunningNormalizer normalizer_;
  std::optional<ValueNetwork> value_;
};

}  // namespace exo
