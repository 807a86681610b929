#pragma once
// Collecting experience: one worker runs one environment with the current policy.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/learn/gae.h"
#include "core/nn/gaussian_policy.h"
#include "core/nn/running_normalizer.h"
#include "core/sim/environment.h"

namespace exo {

/// Experience of one or more workers, one column / entry per environment step.
struct RolloutBatch {
  Eigen::MatrixXf observations;  ///< normalised observations s_i (observation size x T)
  Eigen::MatrixXf actions;       ///< sampled actions a_i (action size x T)
  std::vector<double> rewards;   ///< r_i
  std::vector<StepEnd> ends;     ///< how step i ended its episode
  /// steps with ends[i] == kTruncated, ascending, and the normalised observation after each
  /// (one column per entry), for bootstrapping V(s_{i+1})
  std::vector<Eigen::Index> truncated_steps;
  Eigen::MatrixXf bootstrap_observations;
  std::vector<double> episode_returns;  ///< undiscounted returns of episodes that finished
  std::vector<int> episode_lengths;     ///< their lengths in steps
  RunningNormalizer raw_statistics;     ///< statistics of the raw observations s_i

  Eigen::Index size() const { return static_cast<Eigen::Index>(rewards.size()); }
};

/// What one worker does in one iteration.
struct RolloutSettings {
  int steps = 0;              ///< steps to collect
  int max_episode_steps = 0;  ///< time limit (truncation); 0 = none
  uint64_t seed = 0;          ///< action noise and episode seeds derive from this
};

/// Runs `env` for settings.steps steps with actions sampled from `policy` on observations
/// normalised by the frozen `normalizer`. Starts a new episode at the beginning (Reset with a
/// seed derived from settings.seed and the episode's index) and after every episode end. An
/// episode still running after the last step is marked kTruncated (it bootstraps) but is not
/// reported in episode_returns. Deterministic for a given seed. Call from the worker's thread;
/// `policy` and `normalizer` are only read. Throws std::runtime_error on a non-finite
/// observation or reward (naming the step).
RolloutBatch CollectRollout(Environment& env, const GaussianPolicy& policy,
                            const RunningNormalizer& normalizer, const RolloutSettings& settings);

/// The batches one after the other (in the given order), episode lists and statistics merged.
/// Throws std::invalid_argument when `parts` is empty.
RolloutBatch ConcatenateRollouts(const std::vector<RolloutBatch>& parts);

}  // namespace exo
