// exobalance-cli recognizer train --db FILE [--out DIR] [--which balance|compliance|both]
//   [--epochs N] [--lr RATE] [--final-lr RATE] [--batch N] [--seed N] [--split-seed N]
//   [--test-fraction F]
// exobalance-cli recognizer evaluate --db FILE [--models DIR] [--samples held-out|all] [--json]
//
// Trains the balance (Table 4) and compliance (Table 5) prediction networks on a process
// database, split by episode, and writes DIR/balance.model, DIR/compliance.model and
// DIR/training.json (loss curves, sizes, held-out figures). evaluate recomputes the held-out
// figures of the models in DIR on the same split (the split seed and fraction are in each
// model's metadata), or on every sample with --samples all (a database the networks never saw);
// --json prints {"balance": {...}, "compliance": {...}} with the accuracy, precision and recall of
// the abnormal class, the number of samples, the persistence baseline (the next step's condition
// = this step's: "persistence", with counts) and "beats_persistence" (a higher accuracy and a
// higher recall than persistence), and the same per source of the data ("by_source").

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "app/cli/cli_args.h"
#include "app/cli/recognizer_commands.h"
#include "app/cli/recognizer_support.h"
#include "core/control/optimal_gait_controller.h"
#include "core/learn/recognizer_training.h"

namespace exo::cli {
namespace {

namespace fs = std::filesystem;
using Kind = SupervisedModel::Kind;

std::string ModelPath(const std::string& dir, Kind kind) {
  return dir + "/" + std::string(SupervisedModel::KindName(kind)) + ".model";
}

int Train(const Args& args) {
  if (!args.Has("db")) throw UsageError("--db FILE is required");
  const std::string db_path = args.String("db", "");
  if (!fs::exists(db_path))
    throw std::runtime_error("process database '" + db_path + "' does not exist");
  const std::string out = args.String("out", DefaultRecognizerDir());
  const std::string which = args.String("which", "both");
  if (which != "both" && which != "balance" && which != "compliance") {
    throw UsageError("--which must be balance, compliance or both, got '" + which + "'");
  }
  RecognizerTrainingOptions o;
  o.optimiser.epochs = static_cast<int>(args.Integer("epochs", 200, 1, 100000));
  o.optimiser.batch_size = static_cast<int>(args.Integer("batch", 256, 1, 1 << 20));
  o.optimiser.learning_rate = static_cast<float>(args.Number("lr", 1e-3, 1e-7, 1.0));
  o.optimiser.final_learning_rate =
      static_cast<float>(args.Number("final-lr", o.optimiser.learning_rate * 0.1, 1e-8, 1.0));
  o.optimiser.seed = static_cast<uint64_t>(args.Integer("seed", 1, 0, 1LL << 62));
  o.init_seed = o.optimiser.seed;
  o.split_seed = static_cast<uint64_t>(args.Integer("split-seed", 1, 0, 1LL << 62));
  o.test_fraction = args.Number("test-fraction", 0.2, 0.01, 0.9);
  fs::create_directories(out);

  ProcessDatabase db(db_path);
  const LoadedTransitions data = LoadAll(db, kBalanceSet | kComplianceSet);
  nlohmann::json runs = nlohmann::json::array();
  for (const DatasetRunRecord& r : db.Runs()) {
    runs.push_back({{"id", r.id},
                    {"source", ProcessSourceName(r.info.source)},
                    {"policy", r.info.policy_path},
                    {"policy_crc32", Hex32(r.info.policy_crc32)},
                    {"stochastic", r.info.stochastic},
                    {"balance_period", r.info.balance_period},
                    {"compliance_period", r.info.compliance_period},
                    {"note", r.info.note},
                    {"code_version", r.info.code_version}});
  }
  const nlohmann::json provenance = {{"code_version", CodeVersion()},
                                     {"database", fs::absolute(db_path).string()},
                                     {"dataset_runs", runs}};
  nlohmann::json report;
  for (Kind kind : {Kind::kBalance, Kind::kCompliance}) {
    const std::string name(SupervisedModel::KindName(kind));
    if (which != "both" && which != name) continue;
    const RecognizerDataset set = kind == Kind::kBalance
                                      ? MakeBalanceDataset(data.samples, data.keys)
                                      : MakeComplianceDataset(data.samples, data.keys);
    std::cerr << name << ": " << set.size() << " samples" << std::endl;
    const auto t0 = std::chrono::steady_clock::now();
    RecognizerTrainingResult r = TrainRecognizerNetwork(
        set, o, provenance.dump(), [&](int epoch, double train, double validation) {
          if (epoch % 10 == 0 || epoch + 1 == o.optimiser.epochs) {
            std::fprintf(
                stderr, "  %s epoch %d: train loss %.5f, validation loss %.5f (%.0f s)\n",
                name.c_str(), epoch + 1, train, validation,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
          }
        });
    r.model.Save(ModelPath(out, kind));
    nlohmann::json meta = nlohmann::json::parse(r.model.metadata());
    meta["train_loss"] = r.report.train_loss;
    meta["validation_loss"] = r.report.validation_loss;
    report[name] = meta;
    std::cerr << name << ": held-out accuracy " << r.test.Accuracy() << ", precision "
              << r.test.Precision() << ", recall " << r.test.Recall() << " (" << r.test.Total()
              << " samples) -> " << ModelPath(out, kind) << std::endl;
  }
  std::ofstream(out + "/training.json") << report.dump(1) << "\n";
  nlohmann::json summary;
  for (const auto& [name, meta] : report.items()) summary[name] = meta["test"];
  std::cout << summary.dump() << "\n";
  return 0;
}

// The network's and persistence's figures on `indices`, and which one wins.
nlohmann::json CompareWithPersistence(const SupervisedModel& model, const RecognizerDataset& set,
                                      const std::vector<Eigen::Index>& indices) {
  const BinaryMetrics m = EvaluateRecognizerNetwork(model, set, indices);
  const BinaryMetrics persistence = EvaluatePersistence(set, indices);
  nlohmann::json j = MetricsJson(m);
  j["persistence"] = MetricsJson(persistence);
  j["beats_persistence"] = BeatsPersistence(m, persistence);
  return j;
}

int Evaluate(const Args& args) {
  if (!args.Has("db")) throw UsageError("--db FILE is required");
  const std::string db_path = args.String("db", "");
  const std::string samples = args.String("samples", "held-out");
  if (samples != "held-out" && samples != "all") {
    throw UsageError("--samples must be held-out or all, got '" + samples + "'");
  }
  if (!fs::exists(db_path))
    throw std::runtime_error("process database '" + db_path + "' does not exist");
  const std::string dir = args.String("models", DefaultRecognizerDir());
  ProcessDatabase db(db_path);
  const LoadedTransitions data = LoadAll(db, kBalanceSet | kComplianceSet);
  nlohmann::json j;
  for (Kind kind : {Kind::kBalance, Kind::kCompliance}) {
    const std::string name(SupervisedModel::KindName(kind));
    const auto model = LoadRecognizerModel(ModelPath(dir, kind), kind);
    const nlohmann::json meta = nlohmann::json::parse(model->metadata());
    const double fraction = meta.at("split").at("test_fraction").get<double>();
    const uint64_t seed = meta.at("split").at("seed").get<uint64_t>();
    const RecognizerDataset set = kind == Kind::kBalance
                                      ? MakeBalanceDataset(data.samples, data.keys)
                                      : MakeComplianceDataset(data.samples, data.keys);
    const EpisodeSplit split = SplitByEpisode(set.episode_keys, fraction, seed);
    // --samples all: every sample, for a database the networks never saw (another seed)
    std::vector<Eigen::Index> test = split.test;
    if (samples == "all") {
      test.resize(static_cast<std::size_t>(set.size()));
      for (Eigen::Index i = 0; i < set.size(); ++i) test[static_cast<std::size_t>(i)] = i;
    }
    const auto t0 = std::chrono::steady_clock::now();
    j[name] = CompareWithPersistence(*model, set, test);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // baselines on the same samples: the majority class, and persistence (the next step's
    // condition equals this step's; also j[name]["persistence"], with its counts)
    int64_t abnormal = 0;
    for (Eigen::Index i : test) abnormal += set.abnormal[static_cast<std::size_t>(i)];
    const double n = static_cast<double>(test.size());
    j[name]["baselines"] = {
        {"majority_class_accuracy",
         n > 0 ? Number(std::max<double>(abnormal, n - abnormal) / n) : nlohmann::json()},
        {"persistence", MetricsJson(EvaluatePersistence(set, test), false)}};
    j[name]["samples"] = samples;
    j[name]["train_samples"] = split.train.size();
    j[name]["batch_forward_us_per_sample"] =
        test.empty() ? nlohmann::json() : Number(1e6 * seconds / static_cast<double>(test.size()));
    // the same comparison per source of the data (training stage k, evaluation)
    std::map<std::string, std::vector<Eigen::Index>> by_source;
    for (Eigen::Index i : test) {
      const StoredTransition& row = data.rows[set.origin[static_cast<std::size_t>(i)]];
      by_source[ProcessSourceName(row.source)].push_back(i);
    }
    for (const auto& [source, indices] : by_source) {
      j[name]["by_source"][source] = CompareWithPersistence(*model, set, indices);
    }
  }
  if (args.Flag("json")) {
    std::cout << j.dump() << "\n";
  } else {
    for (const char* name : {"balance", "compliance"}) {
      const auto& m = j[name];
      const auto& p = m["persistence"];
      std::cout << name << ": accuracy " << m["accuracy"].dump() << ", abnormal-class precision "
                << m["precision"].dump() << ", recall " << m["recall"].dump() << " on "
                << m["test_samples"].dump() << " " << samples << " samples ("
                << m["abnormal_samples"].dump() << " abnormal); persistence "
                << p["accuracy"].dump() << " / " << p["precision"].dump() << " / "
                << p["recall"].dump() << ": "
                << (m["beats_persistence"].get<bool>() ? "beats" : "does not beat")
                << " persistence\n";
    }
  }
  return 0;
}

}  // namespace

int RecognizerCommand(const std::vector<std::string>& argv) {
  if (argv.empty()) throw UsageError("recognizer train | evaluate");
  const std::string sub = argv[0];
  const std::vector<std::string> rest(argv.begin() + 1, argv.end());
  if (sub == "train") {
    return Train(Args(rest,
                      {"db", "out", "which", "epochs", "batch", "lr", "final-lr", "seed",
                       "split-seed", "test-fraction"},
                      {}));
  }
  if (sub == "evaluate") return Evaluate(Args(rest, {"db", "models", "samples"}, {"json"}));
  throw UsageError("unknown recognizer subcommand '" + sub + "' (train | evaluate)");
}

}  // namespace exo::cli
