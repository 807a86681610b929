#pragma once
// Hyper-parameters of TRPO (paper §2.3, Table 10; Schulman et al. 2015, 2016).

#include <cstdint>
#include <vector>

#include "core/nn/activation.h"

namespace exo {

/// Everything that determines a TRPO run; stored in checkpoints. Defaults follow Table 10 where
/// it is unambiguous and OpenAI baselines / Spinning Up otherwise (DESIGN.md "anchors").
///
/// Table 10 lists "learning rate 1 = 0.001" and "learning rate 2 = 1.5" without saying what they
/// apply to. TRPO has no policy learning rate (the step is set by the KL trust region), so:
/// learning rate 1 is taken as the value network's Adam learning rate (value_learning_rate,
/// as Spinning Up's vf_lr = 1e-3); learning rate 2 = 1.5 matches no TRPO quantity (it looks like
/// the 1.5 KL-penalty/learning-rate multiplier of adaptive-KL PPO/TRPO code) and is not used.
struct TrpoConfig {
  int batch_steps = 6000;             ///< environment steps per iteration, all workers (Table 10
                                      ///< "experience buffer size")
  double gamma = 0.98;                ///< discount (Table 10: 0.98 stages 1-2, 0.99 stages 3-4)
  double lambda = 0.97;               ///< GAE λ (Spinning Up; baselines uses 0.98)
  double max_kl = 0.01;               ///< trust region: mean KL(old || new) in nats (Table 10)
  int cg_iterations = 10;             ///< conjugate-gradient iterations (baselines)
  double cg_damping = 0.1;            ///< F + damping·I (baselines)
  /// share of the batch the Fisher-vector products use, (0, 1]; rllab's subsample factor,
  /// 0.1 since the training-speed change (docs/decisions/trpo-update-speed.md)
  double fvp_fraction = 0.1;
  int line_search_steps = 10;         ///< backtracking steps, each halving the step
  bool normalize_advantages = true;   ///< advantages scaled to zero mean and unit std
  int value_epochs = 5;               ///< passes over the batch per iteration for the value fit
  double value_learning_rate = 1e-3;  ///< Adam, value network (Table 10 "learning rate 1")
  int value_minibatch = 256;          ///< samples per Adam step of the value fit
  int workers = 2;                    ///< rollout threads, one environment each
  /// threads of the policy step's batch passes (SplitPolicy), which run while the rollout
  /// threads wait. 1 computes what runs made before this setting did (checkpoint format 1).
  int update_threads = 2;
  /// episode time limit in control steps (a truncation: the value bootstraps); 600 = 20 s at
  /// 30 Hz as in DeepMimic. 0 = only the environment ends episodes.
  int max_episode_steps = 600;
  uint64_t seed = 1;  ///< every random stream derives from this
  /// initial log σ of the Gaussian policy in action units: σ = e^-1.3 ≈ 0.27. With the residual
  /// action of core/control/observation.h (target = reference + scale·a) the initial
  /// exploration is 0.27·scale: 0.11 rad and 0.14 rad/s.
  float initial_log_std = -1.3f;
  std::vector<int> policy_hidden = {512, 512};       ///< Table 1
  std::vector<int> value_hidden = {256, 256};        ///< Table 1
  Activation hidden_activation = Activation::kTanh;  ///< Table 1
  float observation_clip = 10.0f;  ///< normalised observations are clipped to ±this
  /// version of the environment's observation layout; written into exported model files
  uint32_t observation_spec_version = 0;

  /// Throws std::invalid_argument naming the first field out of range, its value and the range.
  void Validate() const;
};

}  // namespace exo
