#include "core/learn/trpo_update.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "core/learn/seed.h"
#include "core/learn/split_policy.h"

namespace exo {
namespace {

Eigen::MatrixXf SelectColumns(const Eigen::MatrixXf& m, const std::vector<Eigen::Index>& columns) {
  Eigen::MatrixXf out(m.rows(), static_cast<Eigen::Index>(columns.size()));
  for (std::size_t i = 0; i < columns.size(); ++i) {
    out.col(static_cast<Eigen::Index>(i)) = m.col(columns[i]);
  }
  return out;
}

// L(θ) − L(θ_old) with L = mean_i exp(log π_θ − log π_old) A_i, and the mean KL(old || θ)
struct Evaluation {
  double improvement;
  double kl;
};

}  // namespace

std::vector<Eigen::Index> RandomSubset(Eigen::Index n, Eigen::Index count, uint64_t seed) {
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::mt19937_64 rng(seed);
  count = std::clamp<Eigen::Index>(count, 0, n);
  // partial Fisher-Yates; the modulo bias (< n / 2^64) is irrelevant here
  for (Eigen::Index i = 0; i < count; ++i) {
    const auto j = i + static_cast<Eigen::Index>(rng() % static_cast<uint64_t>(n - i));
    std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(j)]);
  }
  order.resize(static_cast<std::size_t>(count));
  return order;
}

Eigen::VectorXf ConjugateGradient(
    const std::function<Eigen::VectorXf(const Eigen::VectorXf&)>& multiply,
    const Eigen::VectorXf& b, int iterations, double residual_tolerance) {
  Eigen::VectorXf x = Eigen::VectorXf::Zero(b.size());
  Eigen::VectorXf r = b;
  Eigen::VectorXf p = b;
  double rr = r.cast<double>().squaredNorm();
  for (int k = 0; k < iterations && rr > residual_tolerance; ++k) {
    const Eigen::VectorXf ap = multiply(p);
    const double p_ap = p.cast<double>().dot(ap.cast<double>());
    if (!(p_ap > 0)) {
      break;  // not positive definite along p (numerically): keep what we have
    }
    const auto alpha = static_cast<float>(rr / p_ap);
    x += alpha * p;
    r -= alpha * ap;
    const double rr_new = r.cast<double>().squaredNorm();
    p = r + static_cast<float>(rr_new / rr) * p;
    rr = rr_new;
  }
  return x;
}

PolicyStepResult TrpoPolicyStep(GaussianPolicy& policy, const Eigen::MatrixXf& observations,
                                const Eigen::MatrixXf& actions, const Eigen::VectorXd& advantages,
                                const TrpoConfig& config, uint64_t subsample_seed) {
  PolicyStepResult result;
  const Eigen::Index n = observations.cols();
  if (n == 0) {
    return result;
  }
  SplitPolicy split(policy, config.update_threads);
  const Eigen::VectorXf old_parameters = policy.Parameters();
  const Eigen::VectorXf old_log_std = policy.log_std();
  const Eigen::MatrixXf old_mean = split.ForwardMean(observations);
  const Eigen::VectorXd old_log_prob = policy.LogProb(old_mean, actions);
  // at θ_old the ratio is 1: ∇L = (1/N) Σ A_i ∇ log π(a_i | s_i)
  const Eigen::VectorXf gradient =
      split.LogProbGradient(actions, advantages / static_cast<double>(n));
  if (!gradient.allFinite() || gradient.squaredNorm() == 0.0f) {
    return result;
  }

  const auto fvp_count = std::max<Eigen::Index>(
      1, static_cast<Eigen::Index>(std::ceil(config.fvp_fraction * static_cast<double>(n))));
  if (fvp_count < n) {
    split.ForwardMean(SelectColumns(observations, RandomSubset(n, fvp_count, subsample_seed)));
  }  // else the full batch is still cached from the gradient
  const auto damping = static_cast<float>(config.cg_damping);
  auto fvp = [&](const Eigen::VectorXf& v) -> Eigen::VectorXf {
    return split.FisherVectorProduct(v) + damping * v;
  };
  const Eigen::VectorXf direction = ConjugateGradient(fvp, gradient, config.cg_iterations);
  const double curvature = direction.cast<double>().dot(fvp(direction).cast<double>());
  if (!(curvature > 0) || !direction.allFinite()) {
    return result;
  }
  // ½ βx (F) βx = max_kl  →  β = sqrt(2 max_kl / xᵀFx)
  const auto beta = static_cast<float>(std::sqrt(2.0 * config.max_kl / curvature));
  const Eigen::VectorXf full_step = beta * direction;
  result.expected_improvement = gradient.cast<double>().dot(full_step.cast<double>());

  auto evaluate = [&](const Eigen::VectorXf& parameters) {
    split.SetParameters(parameters);
    policy.SetParameters(parameters);  // its log-std: LogProb's
    const Eigen::MatrixXf& mean = split.ForwardMean(observations);
    const Eigen::VectorXd ratio = (policy.LogProb(mean, actions) - old_log_prob).array().exp();
    const double surrogate = ratio.dot(advantages) / static_cast<double>(n);
    const double baseline = advantages.sum() / static_cast<double>(n);
    return Evaluation{surrogate - baseline,
                      GaussianPolicy::MeanKl(old_mean, old_log_std, mean, policy.log_std())};
  };
  float fraction = 1.0f;
  for (int k = 0; k < config.line_search_steps; ++k, fraction *= 0.5f) {
    const Evaluation e = evaluate(old_parameters + fraction * full_step);
    // the full step meets max_kl to second order, so its true KL is usually a little above it;
    // like OpenAI baselines, accept up to 1.5 max_kl instead of halving every step
    if (std::isfinite(e.kl) && e.kl <= 1.5 * config.max_kl && e.improvement > 0) {
      result.kl = e.kl;
      result.surrogate_improvement = e.improvement;
      result.backtracks = k;
      result.accepted = true;
      return result;
    }
  }
  policy.SetParameters(old_parameters);
  result.backtracks = config.line_search_steps;
  return result;
}

double FitValue(ValueNetwork& value, Adam& adam, const Eigen::MatrixXf& observations,
                const Eigen::VectorXd& targets, int epochs, int minibatch, uint64_t shuffle_seed) {
  const Eigen::Index n = observations.cols();
  Mlp& net = value.network();
  if (n == 0) {
    return 0;
  }
  if (epochs == 0) {
    return (value.Predict(observations).cast<double>() - targets).squaredNorm() /
           static_cast<double>(n);
  }
  const Eigen::Index size = std::min<Eigen::Index>(minibatch, n);
  Eigen::VectorXf parameters = net.Parameters();
  double last_epoch_loss = 0;
  for (int epoch = 0; epoch < epochs; ++epoch) {
    const std::vector<Eigen::Index> order =
        RandomSubset(n, n, DeriveSeed({shuffle_seed, static_cast<uint64_t>(epoch)}));
    double loss_sum = 0;
    Eigen::Index loss_count = 0;
    for (Eigen::Index start = 0; start < n; start += size) {
      const Eigen::Index m = std::min(size, n - start);
      Eigen::MatrixXf x(observations.rows(), m);
      Eigen::RowVectorXf y(m);
      for (Eigen::Index j = 0; j < m; ++j) {
        const Eigen::Index column = order[static_cast<std::size_t>(start + j)];
        x.col(j) = observations.col(column);
        y[j] = static_cast<float>(targets[column]);
      }
      const Eigen::RowVectorXf error = net.Forward(x).row(0) - y;
      loss_sum += error.cast<double>().squaredNorm();
      loss_count += m;
      // d/dV of mean((V − y)²) = 2 (V − y) / m
      net.ZeroGradient();
      net.Backward(error * (2.0f / static_cast<float>(m)));
      adam.Step(parameters, net.Gradient());
      net.SetParameters(parameters);
    }
    last_epoch_loss = loss_sum / static_cast<double>(loss_count);
  }
  return last_epoch_loss;
}

}  // namespace exo
