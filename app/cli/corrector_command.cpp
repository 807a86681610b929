// exobalance-cli corrector train --db FILE [--recognizer DIR] [--out DIR] [--pso-samples N]
//   [--epochs N] [--lr RATE] [--batch N] [--seed N] [--split-seed N] [--test-fraction F]
//   [--compliance-objective strap|network]
// exobalance-cli corrector evaluate --db FILE [--recognizer DIR] [--model FILE] [--json]
//
// train: (1) the abnormal samples of the process database — the recognizer flags the BDMG's
// command, or the next step was imbalanced / over the force tolerance — get a PSO correction
// (§4.1, Table 6) scored by the recognizer's networks, stored in the database (resumable: samples
// already corrected are skipped, up to --pso-samples in all); (2) the corrector (§4.2, Table 7)
// is trained on every stored correction, split by episode, and written to DIR/corrector.model.
// --compliance-objective: where the PSO's R_s takes its force from (ComplianceObjective,
// core/learn/command_correction.h; default strap). Corrections are stored per recognizer and
// objective: a run with another objective optimises its samples again.
// evaluate: on the held-out episodes, the corrector's error against the PSO targets and the
// recognizer's scores of X, the PSO's Z and the corrector's Ẑ, and the single-sample latency.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <unordered_map>
#include <unordered_set>

#include "app/cli/cli_args.h"
#include "app/cli/recognizer_commands.h"
#include "app/cli/recognizer_support.h"
#include "core/control/optimal_gait_controller.h"
#include "core/learn/command_correction.h"
#include "core/learn/seed.h"

namespace exo::cli {
namespace {

namespace fs = std::filesystem;
using Kind = SupervisedModel::Kind;
using Clock = std::chrono::steady_clock;

struct Recognizer {
  std::shared_ptr<const SupervisedModel> balance, compliance;
  std::string tag;  // which files scored the corrections
};

Recognizer LoadRecognizer(const std::string& dir) {
  Recognizer r;
  const std::string b = dir + "/balance.model", c = dir + "/compliance.model";
  r.balance = LoadRecognizerModel(b, Kind::kBalance);
  r.compliance = LoadRecognizerModel(c, Kind::kCompliance);
  r.tag = "balance.model " + Hex32(FileCrc32(b)) + ", compliance.model " + Hex32(FileCrc32(c));
  return r;
}

// transitions whose command is abnormal by label or by the recognizer's verdict
std::vector<std::size_t> AbnormalIndices(const LoadedTransitions& data, const Recognizer& rec) {
  AbnormalCommandRecognizer recognizer(rec.balance, rec.compliance);
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < data.samples.size(); ++i) {
    const ProcessSample& s = data.samples[i];
    const bool labelled = ((s.sets & kBalanceSet) && s.ImbalanceNext()) ||
                          ((s.sets & kComplianceSet) && s.OverloadNext());
    if (labelled || recognizer.Assess(s.input).Abnormal()) out.push_back(i);
  }
  return out;
}

// What scored a PSO correction: the recognizer's files and, unless it is the network (the
// only objective before session 11), the compliance objective.
std::string ScoringTag(const Recognizer& rec, ComplianceObjective objective) {
  return objective == ComplianceObjective::kNetwork
             ? rec.tag
             : rec.tag + ", R_s " + ComplianceObjectiveName(objective);
}

// The least strap force over Ω: the loaded joint scanned over [min(X, Y), max(X, Y)] (the strap
// force depends on that joint alone), N.
double LeastStrapForceInOmega(const RecognizerInput& in) {
  const auto j = static_cast<std::size_t>(in.force_leg);
  const double lo = std::min(in.command[j], in.nearest[j]);
  const double hi = std::max(in.command[j], in.nearest[j]);
  std::array<double, kExoJointCount> z = in.command;
  double least = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 100; ++k) {
    z[j] = lo + (hi - lo) * k / 100.0;
    least = std::min(least, StrapForceAtCommand(in, z.data()));
  }
  return least;
}

ComplianceObjective ParseComplianceObjective(const std::string& name) {
  if (name == "strap") return ComplianceObjective::kStrapModel;
  if (name == "network") return ComplianceObjective::kNetwork;
  throw UsageError("--compliance-objective must be strap or network, not '" + name + "'");
}

// The stored PSO corrections scored as `tag` says (CorrectionRecord::recognizer).
std::vector<CorrectionRecord> CorrectionsOf(const ProcessDatabase& db, const std::string& tag) {
  std::vector<CorrectionRecord> out = db.LoadCorrections();
  std::erase_if(out, [&](const CorrectionRecord& c) { return c.recognizer != tag; });
  return out;
}

int Train(const Args& args) {
  if (!args.Has("db")) throw UsageError("--db FILE is required");
  const std::string db_path = args.String("db", "");
  if (!fs::exists(db_path))
    throw std::runtime_error("process database '" + db_path + "' does not exist");
  const std::string rec_dir = args.String("recognizer", DefaultRecognizerDir());
  const std::string out = args.String("out", DefaultCorrectorDir());
  const int64_t pso_samples = args.Integer("pso-samples", 3000, 0, 1LL << 30);
  const uint64_t seed = static_cast<uint64_t>(args.Integer("seed", 1, 0, 1LL << 62));
  const ComplianceObjective compliance_term =
      ParseComplianceObjective(args.String("compliance-objective", "strap"));
  CorrectorTrainingOptions o;
  o.optimiser.epochs = static_cast<int>(args.Integer("epochs", 30, 1, 100000));
  o.optimiser.batch_size = static_cast<int>(args.Integer("batch", 128, 1, 1 << 20));
  o.optimiser.learning_rate = static_cast<float>(args.Number("lr", 1e-3, 1e-7, 1.0));
  o.optimiser.final_learning_rate = o.optimiser.learning_rate * 0.1f;
  o.optimiser.seed = seed;
  o.init_seed = seed;
  o.split_seed = static_cast<uint64_t>(args.Integer("split-seed", 1, 0, 1LL << 62));
  o.test_fraction = args.Number("test-fraction", 0.2, 0.01, 0.9);
  fs::create_directories(out);

  ProcessDatabase db(db_path);
  const Recognizer rec = LoadRecognizer(rec_dir);
  const std::string tag = ScoringTag(rec, compliance_term);
  const LoadedTransitions data = LoadAll(db, kBalanceSet | kComplianceSet);
  std::vector<std::size_t> candidates = AbnormalIndices(data, rec);
  // PSO results of another recognizer scored other networks: they do not count (a transition
  // optimised again gets its result replaced)
  const std::vector<CorrectionRecord> corrections = CorrectionsOf(db, tag);
  std::unordered_set<int64_t> done;
  for (const CorrectionRecord& c : corrections) done.insert(c.transition_id);
  std::mt19937_64 rng(DeriveSeed({seed, 21}));
  std::shuffle(candidates.begin(), candidates.end(), rng);
  std::cerr << candidates.size() << " abnormal transitions of " << data.samples.size() << ", "
            << done.size() << " corrected already" << std::endl;

  // (1) PSO corrections, stored in batches so that an interrupted run keeps its work
  CommandObjective objective(*rec.balance, *rec.compliance, compliance_term);
  const PsoOptions pso;  // Table 6
  std::vector<CorrectionRecord> batch;
  int64_t stored = static_cast<int64_t>(done.size()), ran = 0, terminated = 0;
  double improvement = 0;
  const auto t0 = Clock::now();
  for (std::size_t i : candidates) {
    if (stored >= pso_samples) break;
    const StoredTransition& t = data.rows[i];
    if (done.count(t.id)) continue;
    const uint64_t sample_seed = DeriveSeed({seed, 22, static_cast<uint64_t>(t.id)});
    const CorrectionOutcome c = OptimizeCommand(objective, t.sample.input, pso, sample_seed);
    CorrectionRecord r;
    r.transition_id = t.id;
    r.z = c.z;
    r.objective = c.best.objective;
    r.r_b = c.best.r_b;
    r.r_s = c.best.r_s;
    r.original_objective = c.original.objective;
    r.iterations = c.iterations;
    r.evaluations = c.evaluations;
    r.terminated = c.terminated;
    r.seed = sample_seed;
    r.recognizer = tag;
    batch.push_back(r);
    ++stored;
    ++ran;
    terminated += c.terminated ? 1 : 0;
    improvement += c.best.objective - c.original.objective;
    if (batch.size() >= 50) {
      db.StoreCorrections(batch);
      batch.clear();
      const double s = std::chrono::duration<double>(Clock::now() - t0).count();
      std::fprintf(
          stderr, "  PSO %lld/%lld: %.1f ms per sample, %.0f %% reached 0.95, mean f_z gain %.3f\n",
          static_cast<long long>(stored), static_cast<long long>(pso_samples), 1e3 * s / ran,
          100.0 * terminated / ran, improvement / ran);
    }
  }
  if (!batch.empty()) db.StoreCorrections(batch);
  const double pso_seconds = std::chrono::duration<double>(Clock::now() - t0).count();

  // (2) the corrector on every stored correction
  std::unordered_map<int64_t, std::size_t> by_id;
  for (std::size_t i = 0; i < data.rows.size(); ++i) by_id[data.rows[i].id] = i;
  std::vector<ProcessSample> samples;
  std::vector<std::array<double, kExoJointCount>> targets;
  std::vector<int64_t> keys;
  double stored_terminated = 0, stored_gain = 0;
  for (const CorrectionRecord& c : CorrectionsOf(db, tag)) {
    auto it = by_id.find(c.transition_id);
    if (it == by_id.end()) continue;
    samples.push_back(data.samples[it->second]);
    targets.push_back(c.z);
    keys.push_back(data.keys[it->second]);
    stored_terminated += c.terminated ? 1 : 0;
    stored_gain += c.objective - c.original_objective;
  }
  const CorrectorDataset set = MakeCorrectorDataset(samples, targets, keys);
  const nlohmann::json provenance = {
      {"code_version", CodeVersion()},
      {"database", fs::absolute(db_path).string()},
      {"recognizer", tag},
      {"pso",
       {{"particles", pso.particles},
        {"inertia", pso.inertia},
        {"c1", pso.cognitive},
        {"c2", pso.social},
        {"max_velocity_rad", pso.max_velocity},
        {"max_iterations", pso.max_iterations},
        {"termination_fitness", *pso.termination_value},
        {"objective", compliance_term == ComplianceObjective::kNetwork
                          ? "0.5 P(balanced) + 0.5 r_s(predicted force)"
                          : "0.5 P(balanced) + 0.5 r_s(strap force at Z)"},
        {"compliance_objective", ComplianceObjectiveName(compliance_term)},
        {"samples", set.size()},
        {"abnormal_candidates", candidates.size()},
        {"run_now", ran},
        {"seconds_now", pso_seconds},
        {"reached_termination_pct", set.size() ? 100.0 * stored_terminated / set.size() : 0.0},
        {"mean_objective_gain", set.size() ? stored_gain / set.size() : 0.0}}}};
  std::cerr << "corrector: " << set.size() << " PSO samples" << std::endl;
  const auto t1 = Clock::now();
  CorrectorTrainingResult r =
      TrainCorrector(set, o, provenance.dump(), [&](int epoch, double train, double val) {
        if (epoch % 10 == 0 || epoch + 1 == o.optimiser.epochs) {
          std::fprintf(stderr, "  corrector epoch %d: train L1 %.5f, validation L1 %.5f (%.0f s)\n",
                       epoch + 1, train, val,
                       std::chrono::duration<double>(Clock::now() - t1).count());
        }
      });
  r.model.Save(out + "/corrector.model");
  nlohmann::json meta = nlohmann::json::parse(r.model.metadata());
  meta["train_loss"] = r.report.train_loss;
  meta["validation_loss"] = r.report.validation_loss;
  std::ofstream(out + "/training.json") << meta.dump(1) << "\n";
  std::cout << nlohmann::json({{"samples", set.size()},
                               {"test_samples", r.test_samples},
                               {"test_mae_rad", r.test_mae_rad},
                               {"test_identity_mae_rad", r.test_identity_mae_rad},
                               {"pso_seconds", pso_seconds},
                               {"train_seconds", r.report.seconds}})
                   .dump()
            << "\n";
  return 0;
}

int Evaluate(const Args& args) {
  if (!args.Has("db")) throw UsageError("--db FILE is required");
  const std::string db_path = args.String("db", "");
  if (!fs::exists(db_path))
    throw std::runtime_error("process database '" + db_path + "' does not exist");
  const Recognizer rec = LoadRecognizer(args.String("recognizer", DefaultRecognizerDir()));
  const auto model = LoadRecognizerModel(
      args.String("model", DefaultCorrectorDir() + "/corrector.model"), Kind::kCorrector);
  const nlohmann::json meta = nlohmann::json::parse(model->metadata());
  const double fraction = meta.at("split").at("test_fraction").get<double>();
  const uint64_t split_seed = meta.at("split").at("seed").get<uint64_t>();
  // correctors before session 11 record no objective: theirs was the network
  const ComplianceObjective compliance_term = ParseComplianceObjective(
      meta.at("pso").value("compliance_objective", std::string("network")));
  const std::string tag = ScoringTag(rec, compliance_term);

  ProcessDatabase db(db_path);
  const LoadedTransitions data = LoadAll(db, kBalanceSet | kComplianceSet);
  std::unordered_map<int64_t, std::size_t> by_id;
  for (std::size_t i = 0; i < data.rows.size(); ++i) by_id[data.rows[i].id] = i;
  CommandObjective objective(*rec.balance, *rec.compliance, compliance_term);
  AbnormalCommandCorrector corrector(model);
  AbnormalCommandRecognizer recognizer(rec.balance, rec.compliance);
  double mae = 0, identity = 0, f_x = 0, f_pso = 0, f_hat = 0;
  // samples with a force: §5.2's strap force at the command, and the least in Ω (the loaded
  // joint at the end of its range nearest the wearer's aim)
  double strap_x = 0, strap_pso = 0, strap_hat = 0, strap_least = 0;
  int64_t n = 0, flagged_x = 0, flagged_hat = 0, flagged_pso = 0, loaded = 0;
  double forward_seconds = 0;
  for (const CorrectionRecord& c : CorrectionsOf(db, tag)) {
    auto it = by_id.find(c.transition_id);
    if (it == by_id.end() || !IsTestEpisode(data.keys[it->second], fraction, split_seed)) continue;
    const RecognizerInput& in = data.samples[it->second].input;
    std::array<double, kExoJointCount> z_hat;
    const auto t0 = Clock::now();
    const bool ok = corrector.Correct(in, &z_hat);
    forward_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    if (!ok) z_hat = in.command;
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      mae += std::abs(z_hat[e] - c.z[e]);
      identity += std::abs(in.command[e] - c.z[e]);
    }
    f_x += objective.Score(in, in.command).objective;
    f_pso += objective.Score(in, c.z).objective;
    f_hat += objective.Score(in, z_hat).objective;
    if (in.force_leg != ForceLeg::kNone) {
      strap_x += StrapForceAtCommand(in, in.command.data());
      strap_pso += StrapForceAtCommand(in, c.z.data());
      strap_hat += StrapForceAtCommand(in, z_hat.data());
      strap_least += LeastStrapForceInOmega(in);
      ++loaded;
    }
    RecognizerInput moved = in;
    flagged_x += recognizer.Assess(moved).Abnormal() ? 1 : 0;
    moved.command = z_hat;
    flagged_hat += recognizer.Assess(moved).Abnormal() ? 1 : 0;
    moved.command = c.z;
    flagged_pso += recognizer.Assess(moved).Abnormal() ? 1 : 0;
    ++n;
  }
  if (n == 0) {
    throw std::runtime_error("no held-out PSO corrections in '" + db_path +
                             "' scored as the model's (" + tag + ")");
  }
  const double dn = static_cast<double>(n);
  const auto strap_mean = [&](double sum) {
    return loaded > 0 ? nlohmann::json(sum / static_cast<double>(loaded)) : nlohmann::json();
  };
  const nlohmann::json j = {
      {"test_samples", n},
      {"mae_rad", mae / (4 * dn)},
      {"identity_mae_rad", identity / (4 * dn)},
      {"objective", {{"bdmg", f_x / dn}, {"pso", f_pso / dn}, {"corrector", f_hat / dn}}},
      {"still_flagged_pct",
       {{"bdmg", 100.0 * flagged_x / dn},
        {"pso", 100.0 * flagged_pso / dn},
        {"corrector", 100.0 * flagged_hat / dn}}},
      {"compliance_objective", ComplianceObjectiveName(compliance_term)},
      {"strap_force_at_command_n",
       {{"samples", loaded},
        {"bdmg", strap_mean(strap_x)},
        {"pso", strap_mean(strap_pso)},
        {"corrector", strap_mean(strap_hat)},
        {"least_in_omega", strap_mean(strap_least)}}},
      {"corrector_forward_us", 1e6 * forward_seconds / dn}};
  if (args.Flag("json")) {
    std::cout << j.dump() << "\n";
  } else {
    std::printf(
        "corrector on %lld held-out PSO samples: |Z^ - Z| %.4f rad (no correction %.4f); mean "
        "f_z BDMG %.3f, PSO %.3f, corrector %.3f; still flagged %.1f / %.1f / %.1f %%; forward "
        "%.1f us\n",
        static_cast<long long>(n), mae / (4 * dn), identity / (4 * dn), f_x / dn, f_pso / dn,
        f_hat / dn, 100.0 * flagged_x / dn, 100.0 * flagged_pso / dn, 100.0 * flagged_hat / dn,
        1e6 * forward_seconds / dn);
  }
  return 0;
}

}  // namespace

int CorrectorCommand(const std::vector<std::string>& argv) {
  if (argv.empty()) throw UsageError("corrector train | evaluate");
  const std::string sub = argv[0];
  const std::vector<std::string> rest(argv.begin() + 1, argv.end());
  if (sub == "train") {
    return Train(Args(rest,
                      {"db", "recognizer", "out", "pso-samples", "epochs", "batch", "lr", "seed",
                       "split-seed", "test-fraction", "compliance-objective"},
                      {}));
  }
  if (sub == "evaluate") return Evaluate(Args(rest, {"db", "recognizer", "model"}, {"json"}));
  throw UsageError("unknown corrector subcommand '" + sub + "' (train | evaluate)");
}

}  // namespace exo::cli
