#pragma once
// Supervised training of MLPs (paper §3 Tables 4-5, §4.2 Table 7): minibatch Adam on normalised
// inputs, cross-entropy / squared / absolute losses, a train/test split by episode, and the
// confusion counts of a binary "abnormal" class.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <random>
#include <span>
#include <vector>

#include "core/nn/activation.h"
#include "core/nn/mlp.h"

namespace exo {

/// Loss of a supervised network.
enum class SupervisedLoss {
  kSoftmaxCrossEntropy,  ///< targets: 1 x N class indices; outputs: logits, one per class
  kMeanSquared,          ///< (1/B) Σ_i Σ_j (y_ij − t_ij)²
  kMeanAbsolute,         ///< (1/B) Σ_i Σ_j |y_ij − t_ij| (§4.2's L1 loss)
};

/// Optimiser and schedule.
struct SupervisedOptions {
  int epochs = 200;
  int batch_size = 256;
  /// Adam step size at the start, decayed by a cosine to final_learning_rate at the last epoch.
  /// Decision: the paper's 0.1 makes Adam diverge on these ReLU networks (each step moves every
  /// weight by up to 0.1, larger than the weights themselves); 1e-3 is Adam's published default.
  float learning_rate = 1e-3f;
  float final_learning_rate = 1e-4f;
  uint64_t seed = 1;  ///< minibatch order
  /// cross-entropy only: weight of each class in the loss (empty: all 1)
  std::vector<float> class_weights;
};

/// What training did.
struct SupervisedReport {
  std::vector<double> train_loss;       ///< mean loss per epoch (during the epoch)
  std::vector<double> validation_loss;  ///< per epoch, when validation data were given
  int best_epoch = -1;                  ///< epoch whose parameters were kept (by validation)
  int64_t updates = 0;
  double seconds = 0;
};

/// Called after every epoch: (epoch 0-based, train loss, validation loss or NaN).
using SupervisedProgress = std::function<void(int, double, double)>;

/// A ReLU (or `activation`) MLP `input` → hidden... → `output` (linear), orthogonally
/// initialised from `seed` (gain √2 hidden, `output_gain` last layer).
Mlp MakeSupervisedNetwork(int input, const std::vector<int>& hidden, int output, uint64_t seed,
                          float output_gain = 1.0f, Activation activation = Activation::kRelu);

/// Trains `network` in place on `inputs` (already normalised, features x N) and `targets`
/// (see SupervisedLoss). With validation data the parameters of the epoch with the lowest
/// validation loss are kept. Deterministic for a given seed. Throws std::invalid_argument on
/// mismatched sizes or an out-of-range class index.
SupervisedReport TrainSupervised(Mlp& network, const Eigen::MatrixXf& inputs,
                                 const Eigen::MatrixXf& targets, SupervisedLoss loss,
                                 const SupervisedOptions& options,
                                 const Eigen::MatrixXf* validation_inputs = nullptr,
                                 const Eigen::MatrixXf* validation_targets = nullptr,
                                 const SupervisedProgress& progress = {});

/// Mean loss of `network` on a data set (evaluated in chunks).
double SupervisedLossOn(Mlp& network, const Eigen::MatrixXf& inputs, const Eigen::MatrixXf& targets,
                        SupervisedLoss loss, const std::vector<float>& class_weights = {});

/// Network outputs for every column of `inputs`, evaluated in chunks of `chunk` columns.
Eigen::MatrixXf PredictInChunks(Mlp& network, const Eigen::MatrixXf& inputs, int chunk = 4096);

/// Whether episode `episode_key` is held out: a hash of (key, seed) below test_fraction. The
/// side of an episode depends only on its key and the seed, never on which other episodes the
/// data set holds, so a data set that grows keeps every old episode on its side.
bool IsTestEpisode(int64_t episode_key, double test_fraction, uint64_t seed);

/// Indices of samples on each side of the split; a sample's side is its episode's.
struct EpisodeSplit {
  std::vector<Eigen::Index> train;
  std::vector<Eigen::Index> test;
};
/// Splits samples by their episode keys (IsTestEpisode). Throws std::invalid_argument unless
/// 0 < test_fraction < 1.
EpisodeSplit SplitByEpisode(std::span<const int64_t> episode_keys, double test_fraction,
                            uint64_t seed);

/// Confusion counts of the abnormal (positive) class.
struct BinaryMetrics {
  int64_t tp = 0, fp = 0, tn = 0, fn = 0;
  void Add(bool actual_abnormal, bool predicted_abnormal);
  int64_t Total() const { return tp + fp + tn + fn; }
  double Accuracy() const;
  /// tp / (tp + fp); NaN when nothing was predicted abnormal.
  double Precision() const;
  /// tp / (tp + fn); NaN when nothing was abnormal.
  double Recall() const;
};

/// Columns `indices` of `m`.
Eigen::MatrixXf SelectColumns(const Eigen::MatrixXf& m, const std::vector<Eigen::Index>& indices);

}  // namespace exo
