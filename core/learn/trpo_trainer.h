#pragma once
// TRPO training loop (paper §2.3-§2.4): parallel rollouts, GAE, trust-region policy step,
// value fit, checkpoints, export of the deployable PolicyModel, and curriculum hand-over.

#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/learn/trpo_config.h"
#include "core/nn/adam.h"
#include "core/nn/gaussian_policy.h"
#include "core/nn/model_file.h"
#include "core/nn/running_normalizer.h"
#include "core/sim/environment.h"

namespace exo {

/// What one Iterate() did.
struct IterationStats {
  int iteration = 0;        ///< 1 for the first iteration of this trainer's run
  int64_t total_steps = 0;  ///< environment steps so far, this one included
  /// mean undiscounted return / length (steps) of the episodes that finished in this iteration;
  /// NaN when none did
  double mean_episode_return = 0;
  double mean_episode_length = 0;
  int episodes_finished = 0;
  double kl = 0;                     ///< mean KL(old || new) of the accepted step (0: rejected)
  double entropy = 0;                ///< policy entropy after the step, nats
  double surrogate_improvement = 0;  ///< L(new) − L(old) on the batch
  /// value fit: mean squared error of the last epoch of the fit on the previous iteration's
  /// batch, which ran beside this iteration's rollout; NaN in a run's first iteration
  double value_loss = 0;
  bool step_accepted = false;        ///< the line search found a step
  double steps_per_second = 0;       ///< batch steps / seconds
  double seconds = 0;                ///< wall time of the whole iteration
  double rollout_seconds = 0;        ///< of which collecting experience
  /// of which waiting for the previous value fit, concatenation, value predictions and GAE
  double advantage_seconds = 0;
  double policy_step_seconds = 0;    ///< of which the trust-region policy step
  /// CPU time of the process over the same parts (all threads), s: a part that keeps both
  /// cores busy shows twice its wall time; the rollout's includes the value fit beside it
  double rollout_cpu_seconds = 0;
  double advantage_cpu_seconds = 0;
  double policy_step_cpu_seconds = 0;
  /// the value fit reported in value_loss: its own wall and thread CPU time, s (it ran beside
  /// the rollout, so its wall time is not part of `seconds`)
  double value_fit_seconds = 0;
  double value_fit_cpu_seconds = 0;
};

/// TRPO with a Gaussian policy and a learned baseline, one environment per worker thread.
///
/// Determinism: every random stream derives from (config.seed, iteration, stream, worker)
/// (core/learn/seed.h); each worker collects its share of the batch (batch_steps / workers, the
/// remainder to the last) into its own buffer and the shares are concatenated in worker order,
/// so a run is bit-for-bit the same for a given seed and worker count whatever the scheduling.
///
/// Episodes: every iteration each worker starts a fresh episode (Reset with a derived seed).
/// An episode still running when the worker's share is full is cut — bootstrapped from V like a
/// time-limit truncation, not reported in the stats. The trainer thus holds no environment
/// state between iterations, which is what lets a checkpoint resume exactly (Environment has no
/// state save). With a 6000-step batch, 2 workers and 600-step episodes at most 1 in 6 episodes
/// is cut.
///
/// Observation normalisation is frozen during an iteration's rollouts and then updated with the
/// raw observations of that iteration (worker statistics merged in worker order).
///
/// Threads: all members on one (training) thread; Iterate() runs the workers on its own
/// std::threads and joins them before returning; the policy step runs on
/// config.update_threads threads (SplitPolicy), also joined. The value fit of an iteration's
/// batch runs on one more thread beside the next iteration's rollout, which does not read the
/// value network; the next GAE, value(), checkpoints and exports wait for it. It reads only its
/// own copy of the batch, so a run is the same whatever the scheduling.
class TrpoTrainer {
 public:
  /// Makes the environment of worker w (0-based). Called on the constructing thread, in worker
  /// order, once per worker (MuJoCo's XML loader is not thread-safe).
  using EnvironmentFactory = std::function<std::unique_ptr<Environment>(int worker)>;

  /// What a new curriculum stage keeps of the value network.
  enum class ValueInit { kReset, kKeep };

  /// Validates `config` (std::invalid_argument), makes the environments and fresh networks.
  /// Throws std::invalid_argument if the environments disagree on observation/action sizes.
  TrpoTrainer(const TrpoConfig& config, EnvironmentFactory factory);
  ~TrpoTrainer();
  TrpoTrainer(const TrpoTrainer&) = delete;
  TrpoTrainer& operator=(const TrpoTrainer&) = delete;

  /// One iteration: rollouts on all workers, GAE(γ, λ), policy step, value fit, normaliser
  /// update. Rethrows the first worker exception (the trainer is then unchanged).
  IterationStats Iterate();

  const TrpoConfig& config() const { return config_; }
  int iteration() const { return iteration_; }
  int64_t total_steps() const { return total_steps_; }
  int ObservationSize() const { return observation_size_; }
  int ActionSize() const { return action_size_; }
  const GaussianPolicy& policy() const { return policy_; }
  /// The value network after the last iteration's fit (waits for it).
  const ValueNetwork& value() const {
    FinishValueFit();
    return value_;
  }
  const RunningNormalizer& normalizer() const { return normalizer_; }
  const Adam& value_optimizer() const {
    FinishValueFit();
    return value_adam_;
  }
  /// The run's settings as the caller stored them (a JSON text: environment options), saved in
  /// every checkpoint so that a resume needs no options; empty for format-1 checkpoints.
  const std::string& settings() const { return settings_; }
  void SetSettings(std::string settings) { settings_ = std::move(settings); }
  /// The settings stored in the checkpoint at `path` (see settings()), read before the
  /// environments are made. Throws std::runtime_error as FromCheckpoint does.
  static std::string CheckpointSettings(const std::string& path);

  /// The deployable bundle (policy, normalizer; the value network if asked), tagged with
  /// config.observation_spec_version.
  PolicyModel MakePolicyModel(bool include_value = false) const;
  /// MakePolicyModel(include_value).Save(path). Throws std::runtime_error.
  void ExportPolicyModel(const std::string& path, bool include_value = false) const;

  /// Writes the whole training state (config, iteration, total steps, policy, value network,
  /// its Adam state, normalizer) to one versioned file, atomically. The random streams are
  /// functions of (seed, iteration), so this is all a resume needs. Throws std::runtime_error.
  void SaveCheckpoint(const std::string& path) const;
  /// A trainer that continues a checkpoint exactly (same config as stored; `factory` must make
  /// the same environments). Throws std::runtime_error "TRPO checkpoint '<path>': <what>" on a
  /// bad file, or if the environments' sizes differ from the checkpoint's.
  static std::unique_ptr<TrpoTrainer> FromCheckpoint(const std::string& path,
                                                     EnvironmentFactory factory);

  /// Curriculum: start this stage from a previous stage's policy and normalizer; the value
  /// network is the previous one if `value` is kKeep and the model has one (Adam restarts),
  /// else freshly initialised. Iteration and step
  /// counts restart at 0. Throws std::invalid_argument on an observation/action size mismatch.
  void InitializeFrom(const PolicyModel& previous_stage, ValueInit value);
  /// As above from a previous stage's checkpoint (kKeep also keeps its Adam state). Throws
  /// std::runtime_error on a bad file, std::invalid_argument on a size mismatch.
  ///
  /// Spec upgrade: a checkpoint of an older observation spec version with fewer observations
  /// (same actions) is widened: the new observations are appended with zero first-layer weights
  /// and unit-variance normaliser entries, so the policy acts as before until it learns to use
  /// them (the value network's Adam state restarts). This holds only for spec versions that
  /// append (core/control/observation.h says which). Returns the checkpoint's observation count.
  int InitializeFromCheckpoint(const std::string& path, ValueInit value);

 private:
  struct CheckpointState;
  static CheckpointState ReadCheckpoint(const std::string& path);
  void CheckSizes(int observation_size, int action_size, const std::string& what) const;
  // a fresh value network and optimiser from the config's initialisation stream
  void ResetValueNetwork();
  // what the value fit beside the rollout reports
  struct ValueFitResult {
    double loss = 0, seconds = 0, cpu_seconds = 0;
  };
  // waits for the value fit still running, if any, and keeps its result in finished_fit_
  void FinishValueFit() const;

  TrpoConfig config_;
  EnvironmentFactory factory_;
  std::vector<std::unique_ptr<Environment>> environments_;
  int observation_size_ = 0;
  int action_size_ = 0;
  GaussianPolicy policy_;
  ValueNetwork value_;
  Adam value_adam_;
  RunningNormalizer normalizer_;
  int iteration_ = 0;
  int64_t total_steps_ = 0;
  std::string settings_;
  mutable std::future<ValueFitResult> value_fit_;
  // the last finished fit, not yet reported by Iterate (saved in checkpoints: a resumed run
  // reports what the uninterrupted one would)
  mutable std::optional<ValueFitResult> finished_fit_;
};

}  // namespace exo
