#pragma once
// Collects the recognizer's process data (paper §3.1 Table 3, §3.2) by rolling out a BDMG
// policy in the environment of a training stage.
//
// Decision: the TRPO trainer has no hook for recording, so "training stage k" transitions are
// made by rolling out stage k's policy *stochastically* (actions drawn from the Gaussian, exactly
// as CollectRollout does in training) in ExoEnvironment of stage k (its friction, its §5.2
// interaction forces); "evaluation" transitions roll out the policy's mean (deterministic).
// Sampling: a global step counter runs across episodes (with a random offset), and step t is
// recorded in the balance set when counter % balance_period == 0 and in the compliance set when
// counter % compliance_period == 0, until each set has its requested number of samples. Counting
// across episodes spreads samples over the whole episode length even when episodes are shorter
// than the period, as a trainer sampling its experience stream would.

#include <cstdint>
#include <functional>
#include <memory>

#include "core/learn/dataset_sink.h"
#include "core/nn/model_file.h"
#include "core/sim/exo_environment.h"

namespace exo {

/// What one collection run does.
struct CollectionSettings {
  DatasetRunInfo run;              ///< source, periods, stochastic flag, seed, provenance
  int64_t balance_samples = 0;     ///< balance-set samples wanted (needs run.balance_period > 0)
  int64_t compliance_samples = 0;  ///< compliance-set samples wanted (needs compliance_period > 0)
  int64_t max_steps = 0;           ///< give up after this many environment steps (0: no limit)
  int flush_every = 2000;          ///< samples per sink Write
};

/// What a collection run produced.
struct CollectionStats {
  int64_t run_id = 0;
  int64_t samples = 0;  ///< transitions written (a sample may be in both sets)
  int64_t balance_samples = 0;
  int64_t compliance_samples = 0;
  int64_t imbalance_next = 0;  ///< balance-set samples with g = 0
  int64_t overload_next = 0;   ///< compliance-set samples with f_{t+1} above tolerance
  int64_t episodes = 0;
  int64_t steps = 0;
  int64_t non_finite_steps = 0;  ///< steps discarded because the physics diverged
  double seconds = 0;
};

/// Progress callback: called after every sink Write with the running stats.
using CollectionProgress = std::function<void(const CollectionStats&)>;

/// Rolls `policy` out in `env` and hands the transitions to `sink` (BeginRun first). `gait`
/// is the environment's reference (for Y). Deterministic for a given seed and policy. Throws
/// std::invalid_argument on inconsistent settings (a wanted set without a period), what the
/// sink throws, or std::runtime_error if the policy does not fit the environment.
CollectionStats CollectTransitions(ExoEnvironment& env, const PolicyModel& policy,
                                   const ReferenceGait& gait, const CollectionSettings& settings,
                                   DatasetSink& sink, const CollectionProgress& progress = {});

}  // namespace exo
