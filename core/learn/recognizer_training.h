#pragma once
// Training and evaluating the abnormal command recognizer (paper §3): the balance prediction
// network (Table 4: 128/256/64/2, ReLU, cross-entropy, Adam, batch 256) and the compliance
// prediction network (Table 5: 256/512/64/1, batch 256), on process data split by episode.
//
// Labels (core/control/recognizer_input.h): balance class 0 = imbalance at the next step
// (g = 0, the abnormal class), class 1 = balanced. Compliance: regression of f_{t+1} in units
// of kComplianceOutputScaleN with the absolute loss on f/100 N, i.e. the conditional median
// (Table 5's "cross-entropy" cannot apply to a one-output regression; the squared loss
// predicted the mean and lost to persistence: see
// docs/decisions/recognizer-persistence.md); abnormal = AtOrAboveTolerance(f, segment).

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/control/supervised_model.h"
#include "core/learn/process_sample.h"
#include "core/learn/supervised_training.h"

namespace exo {

/// The compliance network's output unit, N (targets are f / this; the file's output scale).
inline constexpr float kComplianceOutputScaleN = 100.0f;

/// One network's data: raw features (columns = samples), targets, and per-sample bookkeeping.
struct RecognizerDataset {
  SupervisedModel::Kind kind = SupervisedModel::Kind::kBalance;
  Eigen::MatrixXf features;           ///< raw (not normalised), features x N
  Eigen::MatrixXf targets;            ///< 1 x N: class index (balance) or f / 100 N
  std::vector<int64_t> episode_keys;  ///< split key of each sample
  std::vector<uint8_t> abnormal;      ///< label's abnormal class (1) per sample
  std::vector<ForceLeg> leg_now;      ///< loaded segment at t (compliance threshold)
  /// the abnormal condition at t itself (b_t = 0; |F_t| above tolerance): the persistence
  /// baseline "the next step is as this one", against which a predictor must be judged
  std::vector<uint8_t> abnormal_now;
  std::vector<std::size_t> origin;  ///< index of each sample in the span it was made from
  Eigen::Index size() const { return features.cols(); }
};

/// The balance data set of the samples in kBalanceSet; `keys[i]` is sample i's episode key.
RecognizerDataset MakeBalanceDataset(std::span<const ProcessSample> samples,
                                     std::span<const int64_t> keys);
/// The compliance data set of the samples in kComplianceSet. Throws std::invalid_argument naming
/// the first sample without joint velocities (NaN: collected before feature spec v3).
RecognizerDataset MakeComplianceDataset(std::span<const ProcessSample> samples,
                                        std::span<const int64_t> keys);

/// How to train one recognizer network.
struct RecognizerTrainingOptions {
  std::vector<int> hidden;           ///< empty: the paper's (Table 4 or 5)
  SupervisedOptions optimiser;       ///< epochs, batch, learning rate, seed
  double test_fraction = 0.2;        ///< held-out share of episodes
  uint64_t split_seed = 1;           ///< which episodes are held out
  double validation_fraction = 0.1;  ///< share of the training episodes for model selection
  uint64_t init_seed = 1;            ///< network initialisation
};

/// Result of training: the model (its metadata JSON records the options, split, sizes and
/// figures, persistence's and whether it beats persistence), the report and the held-out
/// confusion counts.
struct RecognizerTrainingResult {
  SupervisedModel model;
  SupervisedReport report;
  BinaryMetrics test;
  BinaryMetrics test_persistence;  ///< the persistence baseline on the same held-out samples
  int64_t train_samples = 0, validation_samples = 0, test_samples = 0;
};

/// Trains the network of `data.kind` on the training episodes (minus a validation share),
/// keeps the epoch with the lowest validation loss, and evaluates on the held-out episodes.
/// `extra_metadata` (JSON object text) is merged into the model's metadata.
RecognizerTrainingResult TrainRecognizerNetwork(const RecognizerDataset& data,
                                                const RecognizerTrainingOptions& options,
                                                const std::string& extra_metadata = "{}",
                                                const SupervisedProgress& progress = {});

/// Predicted abnormal flags of `model` for samples `indices` of `data` (balance: P(balanced) <
/// balance_threshold; compliance: PredictedOverload(predicted f, leg at t)).
std::vector<uint8_t> PredictAbnormal(const SupervisedModel& model, const RecognizerDataset& data,
                                     const std::vector<Eigen::Index>& indices,
                                     double balance_threshold = 0.5);
/// Confusion counts of the persistence baseline on samples `indices` of `data`: the next step's
/// abnormal condition predicted as this step's (`abnormal_now`).
BinaryMetrics EvaluatePersistence(const RecognizerDataset& data,
                                  const std::vector<Eigen::Index>& indices);
/// Whether a network's counts beat persistence's on the same samples (issue 23): a higher
/// accuracy and a higher recall of the abnormal class. False when a recall is undefined (no
/// abnormal sample): nothing shows that it predicts better than "as now".
bool BeatsPersistence(const BinaryMetrics& network, const BinaryMetrics& persistence);

/// Confusion counts of `model` on samples `indices` of `data`.
BinaryMetrics EvaluateRecognizerNetwork(const SupervisedModel& model, const RecognizerDataset& data,
                                        const std::vector<Eigen::Index>& indices,
                                        double balance_threshold = 0.5);

}  // namespace exo
