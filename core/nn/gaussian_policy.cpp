#include "core/nn/gaussian_policy.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace exo {
namespace {

std::vector<Activation> LayerActivations(std::size_t hidden_layers, Activation hidden) {
  std::vector<Activation> activations(hidden_layers, hidden);
  activations.push_back(Activation::kLinear);
  return activations;
}

std::vector<int> LayerSizes(std::vector<int> hidden, int output) {
  hidden.push_back(output);
  return hidden;
}

}  // namespace

GaussianPolicy::GaussianPolicy(int observation_size, int action_size, const Options& options,
                               std::mt19937_64& rng)
    : mean_(observation_size, LayerSizes(options.hidden, action_size),
            LayerActivations(options.hidden.size(), options.hidden_activation)),
      log_std_(Eigen::VectorXf::Constant(action_size, options.initial_log_std)) {
  mean_.InitializeOrthogonal(rng, options.hidden_gain, options.output_gain);
}

GaussianPolicy::GaussianPolicy(Mlp mean, Eigen::VectorXf log_std)
    : mean_(std::move(mean)), log_std_(std::move(log_std)) {
  if (log_std_.size() != mean_.OutputSize()) {
    throw std::invalid_argument("GaussianPolicy: log-std has " + std::to_string(log_std_.size()) +
                                " entries, the mean network " + std::to_string(mean_.OutputSize()) +
                                " outputs");
  }
}

Eigen::VectorXf GaussianPolicy::Parameters() const {
  Eigen::VectorXf flat(NumParameters());
  flat << mean_.Parameters(), log_std_;
  return flat;
}

void GaussianPolicy::SetParameters(const Eigen::Ref<const Eigen::VectorXf>& parameters) {
  if (parameters.size() != NumParameters()) {
    throw std::invalid_argument("GaussianPolicy::SetParameters: got " +
                                std::to_string(parameters.size()) + " values, expected " +
                                std::to_string(NumParameters()));
  }
  mean_.SetParameters(parameters.head(mean_.NumParameters()));
  log_std_ = parameters.tail(log_std_.size());
}

void GaussianPolicy::Sample(const Eigen::Ref<const Eigen::VectorXf>& observation,
                            std::mt19937_64& rng, Mlp::Workspace& workspace,
                            Eigen::Ref<Eigen::VectorXf> action) const {
  const Eigen::VectorXf& mean = mean_.ForwardOne(observation, workspace);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  for (Eigen::Index j = 0; j < mean.size(); ++j) {
    action[j] = mean[j] + std::exp(log_std_[j]) * normal(rng);
  }
}

double GaussianPolicy::Entropy() const {
  const double half_log_2pi_e = 0.5 * std::log(2.0 * std::numbers::pi * std::numbers::e);
  return log_std_.cast<double>().sum() + half_log_2pi_e * static_cast<double>(log_std_.size());
}

Eigen::VectorXd GaussianPolicy::LogProb(const Eigen::Ref<const Eigen::MatrixXf>& means,
                                        const Eigen::Ref<const Eigen::MatrixXf>& actions) const {
  const Eigen::ArrayXd inv_std = (-log_std_.cast<double>()).array().exp();
  const double constant = -log_std_.cast<double>().sum() - 0.5 * std::log(2.0 * std::numbers::pi) *
                                                               static_cast<double>(log_std_.size());
  Eigen::VectorXd out(actions.cols());
  for (Eigen::Index i = 0; i < actions.cols(); ++i) {
    const Eigen::ArrayXd z = (actions.col(i) - means.col(i)).cast<double>().array() * inv_std;
    out[i] = constant - 0.5 * z.square().sum();
  }
  return out;
}

Eigen::VectorXf GaussianPolicy::LogProbGradient(const Eigen::Ref<const Eigen::MatrixXf>& actions,
                                                const Eigen::Ref<const Eigen::VectorXd>& weights) {
  const Eigen::MatrixXf& means = mean_.LastOutput();
  if (actions.rows() != means.rows() || actions.cols() != means.cols() ||
      weights.size() != actions.cols()) {
    throw std::invalid_argument(
        "GaussianPolicy::LogProbGradient: actions/weights do not match "
        "the batch of the last ForwardMean");
  }
  const Eigen::ArrayXf inv_var = (-2.0f * log_std_).array().exp();
  Eigen::MatrixXf d_mean(means.rows(), means.cols());
  Eigen::VectorXd d_log_std = Eigen::VectorXd::Zero(log_std_.size());
  for (Eigen::Index i = 0; i < actions.cols(); ++i) {
    const Eigen::ArrayXf diff = (actions.col(i) - means.col(i)).array();
    const float w = static_cast<float>(weights[i]);
    // ∂ log π / ∂μ = (a - μ) / σ²;  ∂ log π / ∂s = (a - μ)² / σ² - 1
    d_mean.col(i) = (w * diff * inv_var).matrix();
    d_log_std += weights[i] * (diff.square() * inv_var - 1.0f).cast<double>().matrix();
  }
  mean_.ZeroGradient();
  mean_.Backward(d_mean);
  Eigen::VectorXf flat(NumParameters());
  flat << mean_.Gradient(), d_log_std.cast<float>();
  return flat;
}

Eigen::VectorXf GaussianPolicy::FisherVectorProduct(const Eigen::Ref<const Eigen::VectorXf>& v) {
  if (v.size() != NumParameters()) {
    throw std::invalid_argument("GaussianPolicy::FisherVectorProduct: got " +
                                std::to_string(v.size()) + " values, expected " +
                                std::to_string(NumParameters()));
  }
  const Eigen::Index n_mean = mean_.NumParameters();
  Eigen::MatrixXf jv = mean_.ForwardTangent(v.head(n_mean));
  const float inv_n = 1.0f / static_cast<float>(jv.cols());
  // M = diag(1/σ²) is the KL's Hessian w.r.t. the mean; averaged over the batch
  const Eigen::VectorXf scale = (-2.0f * log_std_).array().exp() * inv_n;
  jv = scale.asDiagonal() * jv;
  mean_.ZeroGradient();
  mean_.Backward(jv);
  Eigen::VectorXf out(NumParameters());
  // the KL's Hessian w.r.t. the log-std is 2 I (and the mean/log-std cross terms vanish)
  out << mean_.Gradient(), 2.0f * v.tail(log_std_.size());
  return out;
}

double GaussianPolicy::MeanKl(const Eigen::Ref<const Eigen::MatrixXf>& mean_old,
                              const Eigen::Ref<const Eigen::VectorXf>& log_std_old,
                              const Eigen::Ref<const Eigen::MatrixXf>& mean_new,
                              const Eigen::Ref<const Eigen::VectorXf>& log_std_new) {
  const Eigen::ArrayXd s0 = log_std_old.cast<double>().array();
  const Eigen::ArrayXd s1 = log_std_new.cast<double>().array();
  const Eigen::ArrayXd var0 = (2.0 * s0).exp();
  const Eigen::ArrayXd inv_2var1 = 0.5 * (-2.0 * s1).exp();
  const double per_sample_constant = (s1 - s0 + var0 * inv_2var1 - 0.5).sum();
  double sum = 0;
  for (Eigen::Index i = 0; i < mean_old.cols(); ++i) {
    const Eigen::ArrayXd d = (mean_old.col(i) - mean_new.col(i)).cast<double>().array();
    sum += (d.square() * inv_2var1).sum();
  }
  const double n = static_cast<double>(mean_old.cols());
  return mean_old.cols() == 0 ? 0.0 : per_sample_constant + sum / n;
}

ValueNetwork::ValueNetwork(int observation_size, const Options& options, std::mt19937_64& rng)
    : net_(observation_size, LayerSizes(options.hidden, 1),
           LayerActivations(options.hidden.size(), options.hidden_activation)) {
  net_.InitializeOrthogonal(rng, 1.0f, 1.0f);
}

ValueNetwork::ValueNetwork(Mlp network) : net_(std::move(network)) {
  if (net_.OutputSize() != 1) {
    throw std::invalid_argument("ValueNetwork: the network has " +
                                std::to_string(net_.OutputSize()) + " outputs, expected 1");
  }
}

Eigen::VectorXf ValueNetwork::Predict(const Eigen::Ref<const Eigen::MatrixXf>& observations) {
  return net_.Forward(observations).row(0).transpose();
}

}  // namespace exo
