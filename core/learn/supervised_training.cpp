#include "core/learn/supervised_training.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "core/learn/seed.h"
#include "core/nn/adam.h"

namespace exo {
namespace {

// loss of one batch (sum over the batch, not the mean) and, if `grad` is given, dL_mean/dy
double BatchLoss(const Eigen::MatrixXf& y, const Eigen::MatrixXf& t, SupervisedLoss loss,
                 const std::vector<float>& class_weights, Eigen::MatrixXf* grad) {
  const Eigen::Index n = y.cols();
  const float inv_n = 1.0f / static_cast<float>(n);
  double total = 0;
  if (grad) grad->resize(y.rows(), n);
  switch (loss) {
    case SupervisedLoss::kSoftmaxCrossEntropy:
      for (Eigen::Index i = 0; i < n; ++i) {
        const auto c = static_cast<Eigen::Index>(t(0, i));
        const float w = class_weights.empty() ? 1.0f : class_weights[static_cast<std::size_t>(c)];
        const float max = y.col(i).maxCoeff();
        const Eigen::VectorXf e = (y.col(i).array() - max).exp();
        const float sum = e.sum();
        total += w * (std::log(static_cast<double>(sum)) - (y(c, i) - max));
        if (grad) {
          grad->col(i) = e / sum;
          (*grad)(c, i) -= 1.0f;
          grad->col(i) *= w * inv_n;
        }
      }
      break;
    case SupervisedLoss::kMeanSquared: {
      const Eigen::MatrixXf d = y - t;
      total = d.squaredNorm();
      if (grad) *grad = 2.0f * inv_n * d;
      break;
    }
    case SupervisedLoss::kMeanAbsolute: {
      const Eigen::MatrixXf d = y - t;
      total = d.cwiseAbs().sum();
      if (grad)
        *grad = inv_n * d.unaryExpr([](float v) { return v > 0 ? 1.0f : v < 0 ? -1.0f : 0.0f; });
      break;
    }
  }
  return total;
}

void CheckData(const Mlp& net, const Eigen::MatrixXf& inputs, const Eigen::MatrixXf& targets,
               SupervisedLoss loss, const std::vector<float>& class_weights, const char* what) {
  const bool ce = loss == SupervisedLoss::kSoftmaxCrossEntropy;
  if (inputs.rows() != net.InputSize() || inputs.cols() != targets.cols() ||
      targets.rows() != (ce ? 1 : net.OutputSize()) || inputs.cols() == 0) {
    throw std::invalid_argument(
        std::string("TrainSupervised: ") + what + " inputs " + std::to_string(inputs.rows()) +
        " x " + std::to_string(inputs.cols()) + ", targets " + std::to_string(targets.rows()) +
        " x " + std::to_string(targets.cols()) + " for a network " +
        std::to_string(net.InputSize()) + " -> " + std::to_string(net.OutputSize()));
  }
  if (ce) {
    if (!class_weights.empty() && static_cast<int>(class_weights.size()) != net.OutputSize()) {
      throw std::invalid_argument("TrainSupervised: " + std::to_string(class_weights.size()) +
                                  " class weights for " + std::to_string(net.OutputSize()) +
                                  " classes");
    }
    for (Eigen::Index i = 0; i < targets.cols(); ++i) {
      const float c = targets(0, i);
      if (!(c >= 0 && c < static_cast<float>(net.OutputSize())) || c != std::floor(c)) {
        throw std::invalid_argument(std::string("TrainSupervised: ") + what + " class index " +
                                    std::to_string(c) + " at sample " + std::to_string(i) +
                                    " is not in [0, " + std::to_string(net.OutputSize()) + ")");
      }
    }
  }
}

}  // namespace

Mlp MakeSupervisedNetwork(int input, const std::vector<int>& hidden, int output, uint64_t seed,
                          float output_gain, Activation activation) {
  std::vector<int> sizes = hidden;
  sizes.push_back(output);
  std::vector<Activation> activations(hidden.size(), activation);
  activations.push_back(Activation::kLinear);
  Mlp net(input, sizes, activations);
  std::mt19937_64 rng(DeriveSeed({seed, 11}));
  net.InitializeOrthogonal(rng, std::sqrt(2.0f), output_gain);
  return net;
}

Eigen::MatrixXf PredictInChunks(Mlp& network, const Eigen::MatrixXf& inputs, int chunk) {
  Eigen::MatrixXf out(network.OutputSize(), inputs.cols());
  for (Eigen::Index start = 0; start < inputs.cols(); start += chunk) {
    const Eigen::Index n = std::min<Eigen::Index>(chunk, inputs.cols() - start);
    out.middleCols(start, n) = network.Forward(inputs.middleCols(start, n));
  }
  return out;
}

double SupervisedLossOn(Mlp& network, const Eigen::MatrixXf& inputs, const Eigen::MatrixXf& targets,
                        SupervisedLoss loss, const std::vector<float>& class_weights) {
  if (inputs.cols() == 0) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::MatrixXf y = PredictInChunks(network, inputs);
  return BatchLoss(y, targets, loss, class_weights, nullptr) / static_cast<double>(inputs.cols());
}

SupervisedReport TrainSupervised(Mlp& network, const Eigen::MatrixXf& inputs,
                                 const Eigen::MatrixXf& targets, SupervisedLoss loss,
                                 const SupervisedOptions& o, const Eigen::MatrixXf* vx,
                                 const Eigen::MatrixXf* vt, const SupervisedProgress& progress) {
  CheckData(network, inputs, targets, loss, o.class_weights, "training");
  const bool validate = vx != nullptr && vt != nullptr && vx->cols() > 0;
  if (validate) CheckData(network, *vx, *vt, loss, o.class_weights, "validation");
  if (o.epochs < 1 || o.batch_size < 1 || !(o.learning_rate > 0) || !(o.final_learning_rate > 0)) {
    throw std::invalid_argument("TrainSupervised: epochs " + std::to_string(o.epochs) + ", batch " +
                                std::to_string(o.batch_size) + ", learning rates " +
                                std::to_string(o.learning_rate) + " -> " +
                                std::to_string(o.final_learning_rate) + " must be positive");
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Eigen::Index n = inputs.cols();
  // Adam with unit step size; the scheduled rate scales its update (Adam's step is linear in
  // the rate, so this is Adam with rate lr_t)
  Adam::Options adam_options;
  adam_options.learning_rate = 1.0f;
  Adam adam(network.NumParameters(), adam_options);
  Eigen::VectorXf params = network.Parameters(), stepped(params.size());
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::mt19937_64 rng(DeriveSeed({o.seed, 12}));
  Eigen::MatrixXf bx, bt, grad;
  SupervisedReport report;
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXf best_params = params;

  for (int epoch = 0; epoch < o.epochs; ++epoch) {
    const double progress_share = o.epochs > 1 ? static_cast<double>(epoch) / (o.epochs - 1) : 1.0;
    const float lr =
        static_cast<float>(o.final_learning_rate + 0.5 * (o.learning_rate - o.final_learning_rate) *
                                                       (1 + std::cos(M_PI * progress_share)));
    std::shuffle(order.begin(), order.end(), rng);
    double epoch_loss = 0;
    for (Eigen::Index start = 0; start < n; start += o.batch_size) {
      const Eigen::Index b = std::min<Eigen::Index>(o.batch_size, n - start);
      bx.resize(inputs.rows(), b);
      bt.resize(targets.rows(), b);
      for (Eigen::Index k = 0; k < b; ++k) {
        const Eigen::Index i = order[static_cast<std::size_t>(start + k)];
        bx.col(k) = inputs.col(i);
        bt.col(k) = targets.col(i);
      }
      const Eigen::MatrixXf& y = network.Forward(bx);
      epoch_loss += BatchLoss(y, bt, loss, o.class_weights, &grad);
      network.ZeroGradient();
      network.Backward(grad);
      stepped = params;
      adam.Step(stepped, network.Gradient());
      params += lr * (stepped - params);
      network.SetParameters(params);
      ++report.updates;
    }
    report.train_loss.push_back(epoch_loss / static_cast<double>(n));
    double vloss = std::numeric_limits<double>::quiet_NaN();
    if (validate) {
      vloss = SupervisedLossOn(network, *vx, *vt, loss, o.class_weights);
      report.validation_loss.push_back(vloss);
      if (vloss < best) {
        best = vloss;
        best_params = params;
        report.best_epoch = epoch;
      }
    }
    if (progress) progress(epoch, report.train_loss.back(), vloss);
  }
  if (validate && report.best_epoch >= 0) {
    network.SetParameters(best_params);
  } else {
    report.best_epoch = o.epochs - 1;
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

bool IsTestEpisode(int64_t episode_key, double test_fraction, uint64_t seed) {
  const uint64_t h = DeriveSeed({seed, static_cast<uint64_t>(episode_key), 13});
  // top 53 bits as a uniform number in [0, 1)
  return static_cast<double>(h >> 11) * 0x1.0p-53 < test_fraction;
}

EpisodeSplit SplitByEpisode(std::span<const int64_t> episode_keys, double test_fraction,
                            uint64_t seed) {
  if (!(test_fraction > 0 && test_fraction < 1)) {
    throw std::invalid_argument("test fraction " + std::to_string(test_fraction) +
                                " is out of range (0, 1)");
  }
  EpisodeSplit split;
  for (std::size_t i = 0; i < episode_keys.size(); ++i) {
    (IsTestEpisode(episode_keys[i], test_fraction, seed) ? split.test : split.train)
        .push_back(static_cast<Eigen::Index>(i));
  }
  return split;
}

void BinaryMetrics::Add(bool actual, bool predicted) {
  if (actual) {
    ++(predicted ? tp : fn);
  } else {
    ++(predicted ? fp : tn);
  }
}

double BinaryMetrics::Accuracy() const {
  return Total() > 0 ? static_cast<double>(tp + tn) / static_cast<double>(Total())
                     : std::numeric_limits<double>::quiet_NaN();
}

double BinaryMetrics::Precision() const {
  return tp + fp > 0 ? static_cast<double>(tp) / static_cast<double>(tp + fp)
                     : std::numeric_limits<double>::quiet_NaN();
}

double BinaryMetrics::Recall() const {
  return tp + fn > 0 ? static_cast<double>(tp) / static_cast<double>(tp + fn)
                     : std::numeric_limits<double>::quiet_NaN();
}

Eigen::MatrixXf SelectColumns(const Eigen::MatrixXf& m, const std::vector<Eigen::Index>& indices) {
  Eigen::MatrixXf out(m.rows(), static_cast<Eigen::Index>(indices.size()));
  for (std::size_t k = 0; k < indices.size(); ++k)
    out.col(static_cast<Eigen::Index>(k)) = m.col(indices[k]);
  return out;
}

}  // namespace exo
