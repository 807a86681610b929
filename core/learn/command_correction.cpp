#include "core/learn/command_correction.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/learn/seed.h"

namespace exo {
namespace {

using Kind = SupervisedModel::Kind;

// One state's feature vector (`fill` writes it) repeated for every candidate command, with the
// candidates' commands in rows [offset, offset + 4).
template <typename Fill>
void CandidateBatch(Fill fill, int features, int offset, const Eigen::MatrixXd& commands,
                    Eigen::MatrixXf* x) {
  x->resize(features, commands.cols());
  fill(x->col(0).data());
  for (Eigen::Index i = 1; i < commands.cols(); ++i) x->col(i) = x->col(0);
  x->middleRows(offset, 4) = commands.cast<float>();
}

}  // namespace

const char* ComplianceObjectiveName(ComplianceObjective c) {
  return c == ComplianceObjective::kNetwork ? "network" : "strap";
}

CommandObjective::CommandObjective(const SupervisedModel& balance,
                                   const SupervisedModel& compliance,
                                   ComplianceObjective compliance_term)
    : balance_(balance),
      compliance_(compliance),
      compliance_term_(compliance_term),
      balance_net_(balance.network()),
      compliance_net_(compliance.network()) {
  if (balance.kind() != Kind::kBalance || compliance.kind() != Kind::kCompliance ||
      balance.InputSize() != kBalanceFeatureCount ||
      compliance.InputSize() != kComplianceFeatureCount || balance.OutputSize() != 2 ||
      compliance.OutputSize() != 1) {
    throw std::invalid_argument(
        "CommandObjective: needs a balance network " + std::to_string(kBalanceFeatureCount) +
        " -> 2 and a compliance network " + std::to_string(kComplianceFeatureCount) + " -> 1");
  }
}

void CommandObjective::Score(const RecognizerInput& input, const Eigen::MatrixXd& commands,
                             Eigen::Ref<Eigen::VectorXd> objective, Eigen::VectorXd* r_b,
                             Eigen::VectorXd* r_s) {
  const Eigen::Index n = commands.cols();
  CandidateBatch([&](float* out) { BalanceFeatures(input, out); }, kBalanceFeatureCount,
                 kBalanceCommandOffset, commands, &balance_x_);
  const Eigen::MatrixXf logits = balance_.PredictBatch(balance_x_, balance_net_);
  // the strap objective needs no compliance network: neither its inputs nor its pass
  const bool network = compliance_term_ == ComplianceObjective::kNetwork;
  Eigen::MatrixXf force;
  if (network) {
    CandidateBatch([&](float* out) { ComplianceFeatures(input, out); }, kComplianceFeatureCount,
                   kComplianceCommandOffset, commands, &compliance_x_);
    force = compliance_.PredictBatch(compliance_x_, compliance_net_);
  }
  if (r_b) r_b->resize(n);
  if (r_s) r_s->resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double pb = 1.0 / (1.0 + std::exp(static_cast<double>(logits(0, i)) - logits(1, i)));
    const double f = network ? std::max(0.0, static_cast<double>(force(0, i)))
                             : StrapForceAtCommand(input, commands.col(i).data());
    const double rs = ComplianceReward(f, input.force_f_max);
    objective[i] = 0.5 * pb + 0.5 * rs;
    if (r_b) (*r_b)[i] = pb;
    if (r_s) (*r_s)[i] = rs;
  }
}

CommandScore CommandObjective::Score(const RecognizerInput& input,
                                     const std::array<double, kExoJointCount>& command) {
  Eigen::MatrixXd c(4, 1);
  for (int e = 0; e < 4; ++e) c(e, 0) = command[static_cast<std::size_t>(e)];
  Eigen::VectorXd f(1), rb, rs;
  Score(input, c, f, &rb, &rs);
  return {f[0], rb[0], rs[0]};
}

CorrectionOutcome OptimizeCommand(CommandObjective& objective, const RecognizerInput& input,
                                  PsoOptions options, uint64_t seed) {
  options.seed = seed;
  Eigen::VectorXd lower(4), upper(4);
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    lower[static_cast<Eigen::Index>(e)] = std::min(input.command[e], input.nearest[e]);
    upper[static_cast<Eigen::Index>(e)] = std::max(input.command[e], input.nearest[e]);
  }
  const PsoObjective f = [&](const Eigen::MatrixXd& x, Eigen::Ref<Eigen::VectorXd> v) {
    objective.Score(input, x, v);
  };
  const PsoResult r = ParticleSwarm(options).Maximize(f, lower, upper);
  CorrectionOutcome out;
  for (std::size_t e = 0; e < kExoJointCount; ++e)
    out.z[e] = r.best_position[static_cast<Eigen::Index>(e)];
  out.best = objective.Score(input, out.z);
  out.original = objective.Score(input, input.command);
  // the BDMG command itself is a point of Ω: never return something the networks score worse
  if (out.original.objective > out.best.objective) {
    out.z = input.command;
    out.best = out.original;
  }
  out.iterations = r.iterations;
  out.evaluations = r.evaluations;
  out.terminated = r.terminated;
  return out;
}

CorrectorDataset MakeCorrectorDataset(std::span<const ProcessSample> samples,
                                      std::span<const std::array<double, kExoJointCount>> z,
                                      std::span<const int64_t> keys) {
  if (samples.size() != z.size() || samples.size() != keys.size()) {
    throw std::invalid_argument("MakeCorrectorDataset: samples, results and keys differ in length");
  }
  CorrectorDataset d;
  const auto n = static_cast<Eigen::Index>(samples.size());
  d.features.resize(kCorrectorFeatureCount, n);
  d.targets.resize(4, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    CorrectorFeatures(samples[i].input, d.features.col(k).data());
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      const double x = samples[i].input.command[e], y = samples[i].input.nearest[e];
      const double share =
          std::abs(y - x) < kNarrowBoxRad ? 0.0 : std::clamp((z[i][e] - x) / (y - x), 0.0, 1.0);
      d.targets(static_cast<Eigen::Index>(e), k) = static_cast<float>(share);
    }
    d.episode_keys.push_back(keys[i]);
  }
  return d;
}

CorrectorTrainingResult TrainCorrector(const CorrectorDataset& data,
                                       const CorrectorTrainingOptions& o,
                                       const std::string& extra_metadata,
                                       const SupervisedProgress& progress) {
  const EpisodeSplit split = SplitByEpisode(data.episode_keys, o.test_fraction, o.split_seed);
  std::vector<Eigen::Index> train, validation;
  const uint64_t validation_seed = DeriveSeed({o.split_seed, 17});
  for (Eigen::Index i : split.train) {
    const bool v =
        o.validation_fraction > 0 && IsTestEpisode(data.episode_keys[static_cast<std::size_t>(i)],
                                                   o.validation_fraction, validation_seed);
    (v ? validation : train).push_back(i);
  }
  if (train.empty() || split.test.empty()) {
    throw std::invalid_argument("TrainCorrector: " + std::to_string(data.size()) +
                                " samples give " + std::to_string(train.size()) + " training and " +
                                std::to_string(split.test.size()) + " test samples");
  }
  // a small output gain: the untrained corrector is close to the identity correction (Z = X)
  Mlp net = MakeSupervisedNetwork(kCorrectorFeatureCount, o.hidden, 4, o.init_seed, 0.01f);
  RunningNormalizer normalizer(kCorrectorFeatureCount);
  const Eigen::MatrixXf train_raw = SelectColumns(data.features, train);
  normalizer.Update(train_raw);
  const Eigen::MatrixXf train_x = normalizer.Normalize(train_raw);
  const Eigen::MatrixXf train_t = SelectColumns(data.targets, train);
  const Eigen::MatrixXf val_x = normalizer.Normalize(SelectColumns(data.features, validation));
  const Eigen::MatrixXf val_t = SelectColumns(data.targets, validation);
  SupervisedReport report = TrainSupervised(net, train_x, train_t, SupervisedLoss::kMeanAbsolute,
                                            o.optimiser, validation.empty() ? nullptr : &val_x,
                                            validation.empty() ? nullptr : &val_t, progress);
  const Eigen::MatrixXf test_raw = SelectColumns(data.features, split.test);
  const Eigen::MatrixXf test_t = SelectColumns(data.targets, split.test);
  const Eigen::MatrixXf predicted =
      PredictInChunks(net, normalizer.Normalize(test_raw)).cwiseMax(0.0f).cwiseMin(1.0f);
  // shares to radians: |Y − X| per joint (X and Y are the last 8 features)
  const Eigen::MatrixXf box =
      (test_raw.bottomRows(4) - test_raw.middleRows(kCorrectorFeatureCount - 8, 4)).cwiseAbs();
  const double denom = static_cast<double>(test_t.size());
  CorrectorTrainingResult r{
      SupervisedModel(Kind::kCorrector, kRecognizerSpecVersion, std::move(net),
                      std::move(normalizer), Eigen::VectorXf::Ones(4)),
      std::move(report),
      (predicted - test_t).cwiseAbs().cwiseProduct(box).sum() / denom,
      test_t.cwiseProduct(box).sum() / denom,
      static_cast<int64_t>(train.size()),
      static_cast<int64_t>(validation.size()),
      static_cast<int64_t>(split.test.size())};

  nlohmann::json meta = nlohmann::json::parse(extra_metadata.empty() ? "{}" : extra_metadata);
  meta["kind"] = "corrector";
  meta["feature_spec_version"] = kRecognizerSpecVersion;
  meta["hidden"] = o.hidden;
  meta["activation"] = "relu";
  meta["output"] =
      "share of the way from X to Y per joint, (Z - X) / (Y - X) (clamped to [0, 1] at run time)";
  meta["loss"] = "L1 (mean over the batch of the sum over the 4 joints)";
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
  meta["samples"] = {
      {"train", r.train_samples}, {"validation", r.validation_samples}, {"test", r.test_samples}};
  meta["best_epoch"] = r.report.best_epoch;
  meta["train_seconds"] = r.report.seconds;
  meta["test"] = {{"mae_rad", r.test_mae_rad}, {"identity_mae_rad", r.test_identity_mae_rad}};
  r.model.set_metadata(meta.dump());
  return r;
}

}  // namespace exo
