#pragma once
// The two learning steps of a TRPO iteration: the trust-region policy step (natural gradient by
// conjugate gradient on Fisher-vector products, backtracking line search under the KL bound)
// and the value-network regression.

#include <Eigen/Core>
#include <cstdint>
#include <functional>

#include "core/learn/trpo_config.h"
#include "core/nn/adam.h"
#include "core/nn/gaussian_policy.h"

namespace exo {

/// Solves A x = b approximately with `iterations` steps of conjugate gradient from x = 0, where
/// `multiply(v)` returns A v for a symmetric positive-definite A. Stops early when r·r falls
/// below `residual_tolerance`.
Eigen::VectorXf ConjugateGradient(
    const std::function<Eigen::VectorXf(const Eigen::VectorXf&)>& multiply,
    const Eigen::VectorXf& b, int iterations, double residual_tolerance = 1e-10);

/// Outcome of one policy step.
struct PolicyStepResult {
  double kl = 0;                     ///< mean KL(old || new) of the accepted step, nats
  double surrogate_improvement = 0;  ///< L(new) − L(old), L = mean(ratio · advantage)
  double expected_improvement = 0;   ///< g · step of the full (unscaled) step
  int backtracks = 0;                ///< halvings before acceptance
  bool accepted = false;             ///< false: no step satisfied the bounds, policy unchanged
};

/// One TRPO step on `policy` for the batch (observations: normalised, one column per sample;
/// advantages already normalised if wanted): g = ∇ mean(ratio·A), x ≈ (F + damping I)⁻¹ g by
/// conjugate gradient with FVPs on a subsample of config.fvp_fraction of the columns (chosen
/// with `subsample_seed`), full step sqrt(2 max_kl / xᵀ(F + damping I)x)·x, then halving until
/// KL ≤ max_kl and the surrogate improves. The batch passes run on config.update_threads
/// threads (SplitPolicy). Training thread only.
PolicyStepResult TrpoPolicyStep(GaussianPolicy& policy, const Eigen::MatrixXf& observations,
                                const Eigen::MatrixXf& actions, const Eigen::VectorXd& advantages,
                                const TrpoConfig& config, uint64_t subsample_seed);

/// Fits `value` to `targets` by minimising the mean squared error with `adam`: `epochs` passes
/// over the batch in minibatches of `minibatch` columns, order shuffled with `shuffle_seed`.
/// Returns the mean squared error over the minibatches of the last epoch (before their steps),
/// or the error on the whole batch when epochs is 0.
double FitValue(ValueNetwork& value, Adam& adam, const Eigen::MatrixXf& observations,
                const Eigen::VectorXd& targets, int epochs, int minibatch, uint64_t shuffle_seed);

/// The first `count` entries of a deterministic random permutation of 0..n-1 (Fisher-Yates on
/// std::mt19937_64(seed), portable), in permutation order.
std::vector<Eigen::Index> RandomSubset(Eigen::Index n, Eigen::Index count, uint64_t seed);

}  // namespace exo
