// exobalance-cli dataset collect --db FILE [--runs DIR] [--sources 1,2,3,4,eval]
//   [--balance N1,N2,N3,N4,NE] [--compliance N4,NE] [--seed N] [--eval-policy FILE]
//   [--max-steps M]
// exobalance-cli dataset summary --db FILE [--json]
//
// Rolls out the BDMG of each training stage (stochastically, in that stage's environment) and
// the final BDMG (deterministically) and stores the transitions with Table 3's sampling periods
// (20/50/50/50 steps in training 1-4, 1 in evaluation) and §3.2's (30 in training 4, 1 in
// evaluation) in a process database (database/process_database.h). Defaults: a tenth of the
// paper's counts (Table 3: 30k/70k/100k/160k/90k; §3.2: 250k/100k).

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "app/cli/cli_args.h"
#include "app/cli/recognizer_commands.h"
#include "app/cli/recognizer_support.h"
#include "app/wiring/controllers.h"
#include "core/control/bdmg_controller.h"
#include "core/learn/process_collector.h"
#include "core/learn/seed.h"

namespace exo::cli {
namespace {

namespace fs = std::filesystem;

std::vector<long long> ParseList(const std::string& option, const std::string& text,
                                 std::size_t n) {
  std::vector<long long> v;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    try {
      std::size_t used = 0;
      const long long x = std::stoll(item, &used);
      if (used != item.size() || x < 0) throw std::invalid_argument(item);
      v.push_back(x);
    } catch (const std::exception&) {
      throw UsageError("--" + option + " expects " + std::to_string(n) +
                       " non-negative integers separated by commas, got '" + text + "'");
    }
  }
  if (v.size() != n) {
    throw UsageError("--" + option + " expects " + std::to_string(n) + " numbers, got '" + text +
                     "'");
  }
  return v;
}

struct PolicyChoice {
  std::string path;
  std::string note;
};

// stage k's final policy, else its latest checkpoint export, else the most advanced stage's
PolicyChoice StagePolicy(const fs::path& runs, int stage) {
  for (const char* name : {"final.policy", "policy_latest.policy"}) {
    const fs::path p = runs / ("stage" + std::to_string(stage)) / name;
    if (fs::exists(p)) {
      return {p.string(), std::string(name) == "final.policy"
                              ? ""
                              : "stage " + std::to_string(stage) +
                                    " not finished: its latest checkpoint export"};
    }
  }
  for (int s = 4; s >= 1; --s) {
    for (const char* name : {"final.policy", "policy_latest.policy"}) {
      const fs::path p = runs / ("stage" + std::to_string(s)) / name;
      if (fs::exists(p)) {
        return {p.string(), "stage " + std::to_string(stage) +
                                " policy does not exist yet: used stage " + std::to_string(s) +
                                "'s " + name};
      }
    }
  }
  throw std::runtime_error("no BDMG policy under '" + runs.string() +
                           "' (stage*/final.policy or stage*/policy_latest.policy)");
}

PolicyChoice EvaluationPolicy(const fs::path& runs, const std::optional<std::string>& given) {
  if (given) return {*given, ""};
  if (fs::exists(app::DefaultBdmgModelPath())) return {app::DefaultBdmgModelPath(), ""};
  PolicyChoice c = StagePolicy(runs, 4);
  c.note = "no shipped BDMG (models/bdmg): the most advanced training policy" +
           (c.note.empty() ? std::string() : " (" + c.note + ")");
  return c;
}

int Collect(const Args& args) {
  if (!args.Has("db")) throw UsageError("--db FILE is required");
  const std::string db_path = args.String("db", "");
  const fs::path runs = args.String("runs", "runs/curriculum");
  const std::vector<long long> balance =
      ParseList("balance", args.String("balance", "3000,7000,10000,16000,9000"), 5);
  const std::vector<long long> compliance =
      ParseList("compliance", args.String("compliance", "25000,10000"), 2);
  const uint64_t seed = static_cast<uint64_t>(args.Integer("seed", 1, 0, 1LL << 62));
  const int64_t max_steps = args.Integer("max-steps", 0, 0, 1LL << 40);
  std::vector<int> sources;  // 1-4 training, 0 evaluation
  {
    std::stringstream s(args.String("sources", "1,2,3,4,eval"));
    std::string item;
    while (std::getline(s, item, ',')) {
      if (item == "eval" || item == "evaluation") {
        sources.push_back(0);
      } else if (item.size() == 1 && item[0] >= '1' && item[0] <= '4') {
        sources.push_back(item[0] - '0');
      } else {
        throw UsageError("--sources lists 1, 2, 3, 4 and eval, got '" + item + "'");
      }
    }
  }
  ProcessDatabase db(db_path);
  SqliteDatasetSink sink(db);
  auto gait =
      std::make_shared<const ReferenceGait>(ReferenceGait::LoadDeepMimic(DefaultGaitPath()));
  const std::string version = CodeVersion();
  constexpr int kBalancePeriods[5] = {1, 20, 50, 50, 50};  // evaluation, training 1-4 (Table 3)
  nlohmann::json report = nlohmann::json::array();
  for (int source : sources) {
    const PolicyChoice policy = source == 0 ? EvaluationPolicy(runs, args.Optional("eval-policy"))
                                            : StagePolicy(runs, source);
    // the trainer replaces its exports atomically (rename): one read sees one version
    const PolicyModel model = LoadBdmgModel(policy.path);
    ExoEnvironmentConfig env_config;
    env_config.stage = Stage(source == 0 ? 4 : source);  // evaluation: the final stage's world
    ExoEnvironment env(env_config, gait);
    CollectionSettings settings;
    settings.run.source = static_cast<ProcessSource>(source);
    settings.run.policy_path = policy.path;
    settings.run.policy_crc32 = FileCrc32(policy.path);
    settings.run.stochastic = source != 0;
    settings.run.balance_period = kBalancePeriods[source];
    settings.run.compliance_period = source == 4 ? 30 : source == 0 ? 1 : 0;
    settings.run.seed = DeriveSeed({seed, static_cast<uint64_t>(source)});
    settings.run.code_version = version;
    settings.run.note = policy.note;
    settings.balance_samples = balance[source == 0 ? 4 : static_cast<std::size_t>(source - 1)];
    settings.compliance_samples = source == 4 ? compliance[0] : source == 0 ? compliance[1] : 0;
    settings.max_steps = max_steps;
    const std::string name = ProcessSourceName(settings.run.source);
    std::cerr << name << ": " << policy.path
              << (policy.note.empty() ? "" : " (" + policy.note + ")") << ", "
              << (settings.run.stochastic ? "stochastic" : "deterministic") << ", periods "
              << settings.run.balance_period << "/" << settings.run.compliance_period << std::endl;
    const CollectionStats st =
        CollectTransitions(env, model, *gait, settings, sink, [&](const CollectionStats& s) {
          std::cerr << "  " << name << ": balance " << s.balance_samples << "/"
                    << settings.balance_samples << ", compliance " << s.compliance_samples << "/"
                    << settings.compliance_samples << ", " << s.episodes << " episodes, " << s.steps
                    << " steps, " << static_cast<int>(s.seconds) << " s" << std::endl;
        });
    report.push_back({{"source", name},
                      {"run_id", st.run_id},
                      {"policy", policy.path},
                      {"policy_crc32", Hex32(settings.run.policy_crc32)},
                      {"note", policy.note},
                      {"balance_samples", st.balance_samples},
                      {"imbalance_next", st.imbalance_next},
                      {"compliance_samples", st.compliance_samples},
                      {"overload_next", st.overload_next},
                      {"episodes", st.episodes},
                      {"steps", st.steps},
                      {"non_finite_steps", st.non_finite_steps},
                      {"seconds", st.seconds}});
  }
  std::cout << report.dump(1) << "\n";
  return 0;
}

int Summary(const Args& args) {
  if (!args.Has("db")) throw UsageError("--db FILE is required");
  const std::string path = args.String("db", "");
  if (!fs::exists(path)) throw std::runtime_error("process database '" + path + "' does not exist");
  ProcessDatabase db(path);
  const auto rows = db.Summary();
  nlohmann::json j = nlohmann::json::array();
  ProcessSourceSummary total;
  for (const ProcessSourceSummary& s : rows) {
    const auto share = [](int64_t a, int64_t b) {
      return b > 0 ? Number(100.0 * a / b) : nlohmann::json();
    };
    j.push_back({{"source", ProcessSourceName(s.source)},
                 {"runs", s.runs},
                 {"episodes", s.episodes},
                 {"samples", s.samples},
                 {"balance",
                  {{"samples", s.balance_samples},
                   {"imbalance_next", s.imbalance_next},
                   {"imbalance_pct", share(s.imbalance_next, s.balance_samples)}}},
                 {"compliance",
                  {{"samples", s.compliance_samples},
                   {"overload_next", s.overload_next},
                   {"overload_pct", share(s.overload_next, s.compliance_samples)},
                   {"force_active", s.force_active}}}});
    total.samples += s.samples;
    total.balance_samples += s.balance_samples;
    total.imbalance_next += s.imbalance_next;
    total.compliance_samples += s.compliance_samples;
    total.overload_next += s.overload_next;
  }
  const auto corrections = db.LoadCorrections();
  if (args.Flag("json")) {
    std::cout << nlohmann::json({{"sources", j}, {"corrections", corrections.size()}}).dump()
              << "\n";
    return 0;
  }
  std::printf("%-11s %6s %8s %8s | %8s %7s %6s | %8s %7s %6s\n", "source", "runs", "episodes",
              "samples", "balance", "g=0", "%", "complnc", ">tol", "%");
  for (const ProcessSourceSummary& s : rows) {
    std::printf("%-11s %6lld %8lld %8lld | %8lld %7lld %6.2f | %8lld %7lld %6.2f\n",
                ProcessSourceName(s.source).c_str(), static_cast<long long>(s.runs),
                static_cast<long long>(s.episodes), static_cast<long long>(s.samples),
                static_cast<long long>(s.balance_samples), static_cast<long long>(s.imbalance_next),
                s.balance_samples ? 100.0 * s.imbalance_next / s.balance_samples : 0.0,
                static_cast<long long>(s.compliance_samples),
                static_cast<long long>(s.overload_next),
                s.compliance_samples ? 100.0 * s.overload_next / s.compliance_samples : 0.0);
  }
  std::printf(
      "total: %lld samples; balance set %lld (%.2f %% imbalance at t+1); compliance set %lld "
      "(%.2f %% above tolerance at t+1); %zu PSO corrections\n",
      static_cast<long long>(total.samples), static_cast<long long>(total.balance_samples),
      total.balance_samples ? 100.0 * total.imbalance_next / total.balance_samples : 0.0,
      static_cast<long long>(total.compliance_samples),
      total.compliance_samples ? 100.0 * total.overload_next / total.compliance_samples : 0.0,
      corrections.size());
  return 0;
}

}  // namespace

int DatasetCommand(const std::vector<std::string>& argv) {
  if (argv.empty()) throw UsageError("dataset collect | summary");
  const std::string sub = argv[0];
  const std::vector<std::string> rest(argv.begin() + 1, argv.end());
  if (sub == "collect") {
    return Collect(
        Args(rest,
             {"db", "runs", "sources", "balance", "compliance", "seed", "eval-policy", "max-steps"},
             {}));
  }
  if (sub == "summary") return Summary(Args(rest, {"db"}, {"json"}));
  throw UsageError("unknown dataset subcommand '" + sub + "' (collect | summary)");
}

}  // namespace exo::cli
