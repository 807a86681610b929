#pragma once
// Diagonal Gaussian policy: mean MLP + state-independent log standard deviation (paper §2.3,
// Table 1: 512-512 tanh).

#include <Eigen/Core>
#include <random>
#include <vector>

#include "core/nn/mlp.h"

namespace exo {

/// π(a | s) = N(μ_θ(s), diag(exp(2 s))) with μ an Mlp and s a learned log-std vector.
///
/// Flat parameters (TRPO's vector) = [mean network parameters, log-std]. Batches are column-major
/// (one column per sample) as in Mlp. Threads: as Mlp — const members concurrently with their
/// own Workspace; batch members (ForwardMean, gradients, FVP) on one thread.
class GaussianPolicy {
 public:
  /// Network shape and initial values.
  struct Options {
    std::vector<int> hidden = {512, 512};  ///< hidden widths (Table 1)
    Activation hidden_activation = Activation::kTanh;
    float initial_log_std = -1.3f;  ///< log σ at start (σ ≈ 0.27 action units)
    float hidden_gain = 1.0f;       ///< orthogonal-init gain, hidden layers
    /// orthogonal-init gain of the output layer; small so that the untrained mean is ≈ 0
    /// (with residual actions: ≈ the reference, i.e. position control)
    float output_gain = 0.01f;
  };

  GaussianPolicy() = default;
  /// A policy for `observation_size` inputs and `action_size` outputs, initialised from `rng`.
  GaussianPolicy(int observation_size, int action_size, const Options& options,
                 std::mt19937_64& rng);
  /// A policy from an existing mean network and log-std (file loading). Throws
  /// std::invalid_argument if log_std's size differs from the network's output size.
  GaussianPolicy(Mlp mean, Eigen::VectorXf log_std);

  int ObservationSize() const { return mean_.InputSize(); }
  int ActionSize() const { return mean_.OutputSize(); }
  const Mlp& mean_network() const { return mean_; }
  Mlp& mean_network() { return mean_; }
  const Eigen::VectorXf& log_std() const { return log_std_; }

  /// Length of the flat parameter vector.
  Eigen::Index NumParameters() const { return mean_.NumParameters() + log_std_.size(); }
  /// Copy of the flat parameters [mean network, log-std].
  Eigen::VectorXf Parameters() const;
  /// Replaces the flat parameters. Throws std::invalid_argument on a length mismatch.
  void SetParameters(const Eigen::Ref<const Eigen::VectorXf>& parameters);

  /// Buffers for the single-sample members (allocates once).
  Mlp::Workspace MakeWorkspace() const { return mean_.MakeWorkspace(); }
  /// Deterministic action (the mean) for one normalised observation. Never allocates.
  const Eigen::VectorXf& Act(const Eigen::Ref<const Eigen::VectorXf>& observation,
                             Mlp::Workspace& workspace) const {
    return mean_.ForwardOne(observation, workspace);
  }
  /// Samples a ~ π(· | observation) into `action` (ActionSize() values) with `rng`. Never
  /// allocates.
  void Sample(const Eigen::Ref<const Eigen::VectorXf>& observation, std::mt19937_64& rng,
              Mlp::Workspace& workspace, Eigen::Ref<Eigen::VectorXf> action) const;

  /// Entropy of π in nats (independent of the state): Σ (s_j + ½ log 2πe).
  double Entropy() const;

  /// Batch mean μ(observations) (ActionSize() x N); caches the batch for the members below.
  const Eigen::MatrixXf& ForwardMean(const Eigen::Ref<const Eigen::MatrixXf>& observations) {
    return mean_.Forward(observations);
  }
  /// log π(a_i | s_i) for each column, given the batch means and this policy's log-std.
  Eigen::VectorXd LogProb(const Eigen::Ref<const Eigen::MatrixXf>& means,
                          const Eigen::Ref<const Eigen::MatrixXf>& actions) const;
  /// Flat gradient of Σ_i w_i log π(a_i | s_i) for the batch of the last ForwardMean.
  Eigen::VectorXf LogProbGradient(const Eigen::Ref<const Eigen::MatrixXf>& actions,
                                  const Eigen::Ref<const Eigen::VectorXd>& weights);
  /// Fisher-vector product F v for the batch of the last ForwardMean: the Hessian of the mean
  /// KL(π_old || π) at π = π_old, analytic for the diagonal Gaussian: the mean block
  /// (1/N) Σ J_iᵀ diag(1/σ²) J_i v (J_i = ∂μ(s_i)/∂θ) and the log-std block 2 v. No damping.
  Eigen::VectorXf FisherVectorProduct(const Eigen::Ref<const Eigen::VectorXf>& v);

  /// Mean over columns of KL(N(μ_old, σ_old²) || N(μ_new, σ_new²)), diagonal Gaussians, nats.
  static double MeanKl(const Eigen::Ref<const Eigen::MatrixXf>& mean_old,
                       const Eigen::Ref<const Eigen::VectorXf>& log_std_old,
                       const Eigen::Ref<const Eigen::MatrixXf>& mean_new,
                       const Eigen::Ref<const Eigen::VectorXf>& log_std_new);

 private:
  Mlp mean_;
  Eigen::VectorXf log_std_;
};

/// State-value network V(s): an Mlp with one linear output (Table 1: 256-256 tanh).
class ValueNetwork {
 public:
  /// Network shape.
  struct Options {
    std::vector<int> hidden = {256, 256};
    Activation hidden_activation = Activation::kTanh;
  };

  ValueNetwork() = default;
  /// Orthogonally initialised (gain 1) from `rng`.
  ValueNetwork(int observation_size, const Options& options, std::mt19937_64& rng);
  /// Wraps an existing network. Throws std::invalid_argument unless it has one output.
  explicit ValueNetwork(Mlp network);

  int ObservationSize() const { return net_.InputSize(); }
  const Mlp& network() const { return net_; }
  Mlp& network() { return net_; }
  /// V for each column of `observations` (normalised), as a vector of N values.
  Eigen::VectorXf Predict(const Eigen::Ref<const Eigen::MatrixXf>& observations);

 private:
  Mlp net_;
};

}  // namespace exo
