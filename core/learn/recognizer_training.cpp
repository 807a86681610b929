#include "core/learn/recognizer_training.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/learn/seed.h"

namespace exo {
namespace {

using Kind = SupervisedModel::Kind;

std::vector<int> PaperHidden(Kind kind) {
  return kind == Kind::kBalance ? std::vector<int>{128, 256, 64} : std::vector<int>{256, 512, 64};
}

nlohmann::json MetricsJson(const BinaryMetrics& m) {
  const auto number = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
  };
  return {{"accuracy", number(m.Accuracy())},
          {"precision", number(m.Precision())},
          {"recall", number(m.Recall())},
          {"test_samples", m.Total()},
          {"tp", m.tp},
          {"fp", m.fp},
          {"tn", m.tn},
          {"fn", m.fn}};
}

}  // namespace

RecognizerDataset MakeBalanceDataset(std::span<const ProcessSample> samples,
                                     std::span<const int64_t> keys) {
  if (samples.size() != keys.size())
    throw std::invalid_argument("MakeBalanceDataset: samples and keys differ in length");
  RecognizerDataset d;
  d.kind = Kind::kBalance;
  std::vector<std::size_t> picked;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (samples[i].sets & kBalanceSet) picked.push_back(i);
  }
  const auto n = static_cast<Eigen::Index>(picked.size());
  d.features.resize(kBalanceFeatureCount, n);
  d.targets.resize(1, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const ProcessSample& s = samples[picked[static_cast<std::size_t>(k)]];
    BalanceFeatures(s.input, d.features.col(k).data());
    d.targets(0, k) = s.balanced_next ? 1.0f : 0.0f;
    d.episode_keys.push_back(keys[picked[static_cast<std::size_t>(k)]]);
    d.abnormal.push_back(s.ImbalanceNext() ? 1 : 0);
    d.leg_now.push_back(s.input.force_leg);
    d.abnormal_now.push_back(s.input.balanced ? 0 : 1);
    d.origin.push_back(picked[static_cast<std::size_t>(k)]);
  }
  return d;
}

RecognizerDataset MakeComplianceDataset(std::span<const ProcessSample> samples,
                                        std::span<const int64_t> keys) {
  if (samples.size() != keys.size())
    throw std::invalid_argument("MakeComplianceDataset: samples and keys differ in length");
  RecognizerDataset d;
  d.kind = Kind::kCompliance;
  std::vector<std::size_t> picked;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (samples[i].sets & kComplianceSet) picked.push_back(i);
  }
  const auto n = static_cast<Eigen::Index>(picked.size());
  d.features.resize(kComplianceFeatureCount, n);
  d.targets.resize(1, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const ProcessSample& s = samples[picked[static_cast<std::size_t>(k)]];
    for (double qd : s.input.exo_qd) {
      if (!std::isfinite(qd)) {
        throw std::invalid_argument(
            "compliance sample " + std::to_string(picked[static_cast<std::size_t>(k)]) +
            " (episode key " + std::to_string(keys[picked[static_cast<std::size_t>(k)]]) +
            ", step " + std::to_string(s.step) +
            ") has no joint velocities: it was collected before recognizer feature spec v3; "
            "collect the dataset again (exobalance-cli dataset collect)");
      }
    }
    ComplianceFeatures(s.input, d.features.col(k).data());
    d.targets(0, k) = static_cast<float>(s.force_next_n) / kComplianceOutputScaleN;
    d.episode_keys.push_back(keys[picked[static_cast<std::size_t>(k)]]);
    d.abnormal.push_back(s.OverloadNext() ? 1 : 0);
    d.leg_now.push_back(s.input.force_leg);
    const double f_now =
        std::sqrt(s.input.force[0] * s.input.force[0] + s.input.force[1] * s.input.force[1] +
                  s.input.force[2] * s.input.force[2]);
    d.abnormal_now.push_back(AtOrAboveTolerance(f_now, s.input.force_leg) ? 1 : 0);
    d.origin.push_back(picked[static_cast<std::size_t>(k)]);
  }
  return d;
}

std::vector<uint8_t> PredictAbnormal(const SupervisedModel& model, const RecognizerDataset& data,
                                     const std::vector<Eigen::Index>& indices,
                                     double balance_threshold) {
  Mlp net = model.network();
  const Eigen::MatrixXf x = model.normalizer().Normalize(SelectColumns(data.features, indices));
  Eigen::MatrixXf y = PredictInChunks(net, x);
  y.array().colwise() *= model.output_scale().array();
  std::vector<uint8_t> flags(indices.size());
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const auto c = static_cast<Eigen::Index>(k);
    if (model.kind() == Kind::kBalance) {
      const double p = 1.0 / (1.0 + std::exp(static_cast<double>(y(0, c)) - y(1, c)));
      flags[k] = p < balance_threshold ? 1 : 0;
    } else {
      const ForceLeg leg = data.leg_now[static_cast<std::size_t>(indices[k])];
      flags[k] = PredictedOverload(y(0, c), leg) ? 1 : 0;
    }
  }
  return flags;
}

BinaryMetrics EvaluatePersistence(const RecognizerDataset& data,
                                  const std::vector<Eigen::Index>& indices) {
  BinaryMetrics m;
  for (Eigen::Index i : indices) {
    const auto k = static_cast<std::size_t>(i);
    m.Add(data.abnormal[k] != 0, data.abnormal_now[k] != 0);
  }
  return m;
}

bool BeatsPersistence(const BinaryMetrics& network, const BinaryMetrics& persistence) {
  // NaN compares false: an undefined recall never beats
  return network.Accuracy() > persistence.Accuracy() && network.Recall() > persistence.Recall();
}

BinaryMetrics EvaluateRecognizerNetwork(const SupervisedModel& model, const RecognizerDataset& data,
                                        const std::vector<Eigen::Index>& indices,
                                        double balance_threshold) {
  const std::vector<uint8_t> predicted = PredictAbnormal(model, data, indices, balance_threshold);
  BinaryMetrics m;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    m.Add(data.abnormal[static_cast<std::size_t>(indices[k])] != 0, predicted[k] != 0);
  }
  return m;
}

RecognizerTrainingResult TrainRecognizerNetwork(const RecognizerDataset& data,
                                                const RecognizerTrainingOptions& o,
                                                const std::string& extra_metadata,
                                                const SupervisedProgress& progress) {
  const EpisodeSplit split = SplitByEpisode(data.episode_keys, o.test_fraction, o.split_seed);
  // validation episodes come out of the training side only, with a derived seed
  std::vector<Eigen::Index> train, validation;
  const uint64_t validation_seed = DeriveSeed({o.split_seed, 17});
  for (Eigen::Index i : split.train) {
    const bool v =
        o.validation_fraction > 0 && IsTestEpisode(data.episode_keys[static_cast<std::size_t>(i)],
                                                   o.validation_fraction, validation_seed);
    (v ? validation : train).push_back(i);
  }
  if (train.empty() || split.test.empty()) {
    throw std::invalid_argument("TrainRecognizerNetwork: " + std::to_string(data.size()) + " " +
                                std::string(SupervisedModel::KindName(data.kind)) +
                                " samples give " + std::to_string(train.size()) + " training and " +
                                std::to_string(split.test.size()) +
                                " test samples; collect more episodes");
  }
  const bool balance = data.kind == Kind::kBalance;
  const int outputs = balance ? 2 : 1;
  const std::vector<int> hidden = o.hidden.empty() ? PaperHidden(data.kind) : o.hidden;
  Mlp net =
      MakeSupervisedNetwork(static_cast<int>(data.features.rows()), hidden, outputs, o.init_seed);

  RunningNormalizer normalizer(static_cast<int>(data.features.rows()));
  const Eigen::MatrixXf train_raw = SelectColumns(data.features, train);
  normalizer.Update(train_raw);
  const Eigen::MatrixXf train_x = normalizer.Normalize(train_raw);
  const Eigen::MatrixXf train_t = SelectColumns(data.targets, train);
  const Eigen::MatrixXf val_x = normalizer.Normalize(SelectColumns(data.features, validation));
  const Eigen::MatrixXf val_t = SelectColumns(data.targets, validation);
  // compliance: the absolute error, whose minimiser is the conditional median of f_{t+1}, not
  // its mean (docs/decisions/recognizer-persistence.md): where a saturated force either stays
  // or ends, the mean falls below the flag while the likely outcome is the overload
  const SupervisedLoss loss =
      balance ? SupervisedLoss::kSoftmaxCrossEntropy : SupervisedLoss::kMeanAbsolute;
  SupervisedReport report = TrainSupervised(net, train_x, train_t, loss, o.optimiser,
                                            validation.empty() ? nullptr : &val_x,
                                            validation.empty() ? nullptr : &val_t, progress);
  Eigen::VectorXf scale = Eigen::VectorXf::Ones(outputs);
  if (!balance) scale[0] = kComplianceOutputScaleN;
  SupervisedModel model(data.kind, kRecognizerSpecVersion, std::move(net), std::move(normalizer),
                        std::move(scale));
  const BinaryMetrics test = EvaluateRecognizerNetwork(model, data, split.test);
  const BinaryMetrics persistence = EvaluatePersistence(data, split.test);

  int64_t abnormal_train = 0;
  for (Eigen::Index i : train) abnormal_train += data.abnormal[static_cast<std::size_t>(i)];
  nlohmann::json meta = nlohmann::json::parse(extra_metadata.empty() ? "{}" : extra_metadata);
  meta["kind"] = SupervisedModel::KindName(data.kind);
  meta["feature_spec_version"] = kRecognizerSpecVersion;
  meta["hidden"] = hidden;
  meta["activation"] = "relu";
  meta["loss"] = balance ? "softmax cross-entropy" : "absolute error on f/100 N (median)";
  meta["optimiser"] = {{"name", "adam"},
                       {"learning_rate", o.optimiser.learning_rate},
                       {"final_learning_rate", o.optimiser.final_learning_rate},
                       {"schedule", "cosine"},
                       {"epochs", o.optimiser.epochs},
                       {"batch_size", o.optimiser.batch_size},
                       {"seed", o.optimiser.seed}};
  meta["init_seed"] = o.init_seed;
  meta["split"] = {{"by", "episode"},
                   {"test_fraction", o.test_fraction},
                   {"seed", o.split_seed},
                   {"validation_fraction", o.validation_fraction}};
  meta["samples"] = {{"train", train.size()},
                     {"validation", validation.size()},
                     {"test", split.test.size()},
                     {"abnormal_train", abnormal_train}};
  meta["best_epoch"] = report.best_epoch;
  meta["train_seconds"] = report.seconds;
  meta["test"] = MetricsJson(test);
  meta["test_persistence"] = MetricsJson(persistence);
  meta["beats_persistence"] = BeatsPersistence(test, persistence);
  if (!balance) {
    meta["abnormal_definition"] = "f_{t+1} >= min(f_max of the segment, 180 N)";
  } else {
    meta["abnormal_definition"] = "b_{t+1} = 0 (not capturable in one step, debounced; core/control/balance_flag.h)";
  }
  model.set_metadata(meta.dump());

  RecognizerTrainingResult r{std::move(model),
                             std::move(report),
                             test,
                             persistence,
                             static_cast<int64_t>(train.size()),
                             static_cast<int64_t>(validation.size()),
                             static_cast<int64_t>(split.test.size())};
  return r;
}

}  // namespace exo
