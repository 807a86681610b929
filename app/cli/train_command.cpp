// train --stage N [--resume CHECKPOINT] [--steps M] [--out DIR] [--init FILE] [--seed S]
//   [--batch STEPS] [--workers W] [--update-threads T] [--fvp-fraction F] [--assist-adaptive START]
//   [--heading-limit RAD] [--min-speed MPS] [--interaction-max N] [--yield-shaping N]
//   [--speed-limit RAD_S] [--strength PCT] [--position-share P] [--admittance-share P]
//   [--learned-gait FILE] [--profile]
// The run's settings (every option but --resume, --init and --profile) are saved in each
// checkpoint: `train --resume CHECKPOINT` alone continues the run; an option given again
// replaces the saved value (said on the console).
// --assist-adaptive START: instead of the stage's linear fade, the training assist starts at
// START and follows the policy: -0.005 after an iteration whose mean episode lasts >= 40 % of the
// limit, +0.005 (up to START) below 20 %. On --resume it continues from the CSV's last value.
// --heading-limit RAD, --min-speed MPS: a training episode ends, as a fall does, once the walking
// heading is more than RAD from +x or the walking speed along +x is below MPS.
// --interaction-max N: stage 4's interaction forces start with F_r uniform in +-min(N, f_max).
// --yield-shaping N: adds the yield reward r_y, (drop of the interaction force in a control
// step) / N. --speed-limit RAD_S: a training episode ends when an exo joint moves faster.
// --strength PCT: the wearer's own hip and knee torque, % of a healthy adult's (WearerMuscles).
// --position-share P, --admittance-share P: shares of episodes in which position or admittance
// control drives the exo joints on the learned gait (--learned-gait, default the shipped one).
// ExoEnvironmentConfig documents each. One progress line per iteration (--profile: and the
// iteration's wall and CPU time per part), a CSV log (train.csv), a checkpoint every 20
// iterations (Table 10's saving interval) and on SIGINT/SIGTERM, a reward plot (reward.png).

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include <nlohmann/json.hpp>

#include <QtGui/QGuiApplication>

#include "app/cli/cli_args.h"
#include "app/cli/commands.h"
#include "app/wiring/training_plot.h"
#include "core/control/bdmg_controller.h"
#include "core/learn/trpo_trainer.h"
#include "core/sim/exo_environment.h"
#include "core/sim/mujoco_handles.h"

namespace exo::cli {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void OnSignal(int) { g_interrupted.store(true); }

constexpr int kSaveInterval = 20;  // iterations (Table 10)

std::string Fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

// the assist of the last row of a train.csv (its last column), `fallback` without one
double LastAssist(const std::string& csv_path, double fallback) {
  std::ifstream in(csv_path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  const std::size_t comma = last.rfind(',');
  if (comma == std::string::npos || last.starts_with("iteration")) return fallback;
  try {
    return std::stod(last.substr(comma + 1));
  } catch (const std::exception&) {
    return fallback;
  }
}

// the options saved with a run (checkpoint settings); --resume, --init and --profile are not
const std::vector<std::string> kRunOptions = {
    "stage", "steps", "out", "seed", "batch", "workers", "update-threads", "fvp-fraction", "assist-adaptive",
    "heading-limit", "min-speed", "interaction-max", "yield-shaping", "speed-limit", "strength",
    "position-share", "admittance-share", "learned-gait"};

// argv with the settings saved in a checkpoint filled in where argv does not give them
std::vector<std::string> WithSavedSettings(const std::vector<std::string>& argv,
                                           const std::string& checkpoint) {
  const std::string text = TrpoTrainer::CheckpointSettings(checkpoint);
  if (text.empty()) return argv;  // a format-1 checkpoint: the options must be given again
  const nlohmann::json saved = nlohmann::json::parse(text);
  std::vector<std::string> merged = argv;
  for (const auto& [name, value] : saved.items()) {
    const std::string flag = "--" + name;
    if (std::find(argv.begin(), argv.end(), flag) != argv.end()) {
      std::cout << "--" << name << ": given again, replaces the checkpoint's " << value.get<std::string>()
                << "\n";
      continue;
    }
    merged.push_back(flag);
    merged.push_back(value.get<std::string>());
  }
  return merged;
}

// the run's settings as saved in checkpoints: the given run options, as strings
std::string RunSettings(const std::vector<std::string>& argv) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i + 1 < argv.size(); ++i) {
    if (!argv[i].starts_with("--")) continue;
    const std::string name = argv[i].substr(2);
    if (std::find(kRunOptions.begin(), kRunOptions.end(), name) != kRunOptions.end()) j[name] = argv[i + 1];
  }
  return j.dump();
}

}  // namespace

int Train(const std::vector<std::string>& given) {
  std::set<std::string> known(kRunOptions.begin(), kRunOptions.end());
  known.insert({"resume", "init"});
  // --resume's value first, so that its saved settings fill the rest
  const Args first(given, known, {"profile"});
  const std::vector<std::string> argv =
      first.Has("resume") ? WithSavedSettings(given, *first.Optional("resume")) : given;
  const Args args(argv, known, {"profile"});
  if (!args.Has("stage")) throw UsageError("--stage N (1-4) is required");
  const int stage_number = static_cast<int>(args.Integer("stage", 1, 1, 4));
  const StageConfig stage = Stage(stage_number);
  const int64_t max_steps = args.Integer("steps", stage.paper_steps, 1, 1LL << 40);
  const std::string out = args.String("out", "runs/stage" + std::to_string(stage_number));
  // the reward plot draws text with QPainter, which needs a QGuiApplication (offscreen is enough)
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  int qt_argc = 1;
  char qt_name[] = "exobalance-cli";
  char* qt_argv[] = {qt_name, nullptr};
  QGuiApplication gui(qt_argc, qt_argv);

  auto gait = std::make_shared<const ReferenceGait>(ReferenceGait::LoadDeepMimic(DefaultGaitPath()));
  ExoEnvironmentConfig env_config;
  env_config.stage = stage;
  // the training assist fades linearly over the stage's steps (set between iterations below)
  auto assist = std::make_shared<std::atomic<double>>(stage.assist_from);
  const auto assist_at = [&stage, max_steps](int64_t steps) {
    const double done = std::clamp(static_cast<double>(steps) / static_cast<double>(max_steps), 0.0, 1.0);
    return stage.assist_from + (stage.assist_to - stage.assist_from) * done;
  };
  env_config.assist_strength = [assist] { return assist->load(); };
  env_config.heading_limit_rad = args.Number("heading-limit", 0.0, 0.0, 3.2);
  env_config.min_speed_mps = args.Number("min-speed", 0.0, 0.0, 2.0);
  env_config.sim.wearer.strength = args.Number("strength", 100 * env_config.sim.wearer.strength, 0.0, 100.0) / 100;
  env_config.position_share = args.Number("position-share", 0.0, 0.0, 1.0);
  env_config.admittance_share = args.Number("admittance-share", 0.0, 0.0, 1.0);
  if (env_config.position_share + env_config.admittance_share > 1) {
    throw UsageError("--position-share + --admittance-share must be at most 1");
  }
  if (env_config.position_share + env_config.admittance_share > 0) {
    env_config.learned_gait = std::make_shared<const ExoTrajectory>(
        ExoTrajectory::Load(args.String("learned-gait", DefaultLearnedGaitPath())));
  }
  env_config.interaction_max_n = args.Number("interaction-max", 0.0, 0.0, 1000.0);
  env_config.yield_shaping_n = args.Number("yield-shaping", 0.0, 0.0, 1000.0);
  env_config.exo_speed_limit_rad_s = args.Number("speed-limit", 0.0, 0.0, 100.0);
  if (env_config.yield_shaping_n > 0 && env_config.yield_shaping_n < 1) {
    throw UsageError("--yield-shaping must be 0 (off) or at least 1 N");
  }
  const bool adaptive = args.Has("assist-adaptive");
  const double adaptive_start = adaptive ? args.Number("assist-adaptive", 0.2, 0.0, 1.0) : 0.0;
  std::filesystem::create_directories(out);  // after the stage and environment options are checked
  const auto factory = [gait, env_config](int) -> std::unique_ptr<Environment> {
    return std::make_unique<ExoEnvironment>(env_config, gait);
  };

  std::unique_ptr<TrpoTrainer> trainer;
  if (auto resume = args.Optional("resume")) {
    trainer = TrpoTrainer::FromCheckpoint(*resume, factory);
    trainer->SetSettings(RunSettings(argv));
    std::cout << "resumed " << *resume << " at iteration " << trainer->iteration() << ", "
              << trainer->total_steps() << " steps\n";
  } else {
    TrpoConfig config;
    config.gamma = stage.gamma;
    config.seed = static_cast<uint64_t>(args.Integer("seed", 1, 0, 1LL << 62));
    config.batch_steps = static_cast<int>(args.Integer("batch", 6000, 100, 1000000));
    config.workers = static_cast<int>(args.Integer("workers", 2, 1, 64));
    config.update_threads = static_cast<int>(args.Integer("update-threads", 2, 1, 64));
    config.fvp_fraction = args.Number("fvp-fraction", config.fvp_fraction, 0.01, 1.0);
    config.max_episode_steps = static_cast<int>(std::lround(env_config.episode_seconds / env_config.sim.control_dt));
    config.observation_spec_version = kObservationSpecVersion;
    trainer = std::make_unique<TrpoTrainer>(config, factory);
    trainer->SetSettings(RunSettings(argv));
    if (auto init = args.Optional("init")) {
      // a previous stage's checkpoint keeps its value network; a bare policy file resets it
      if (init->ends_with(".ckpt")) {
        const int before = trainer->InitializeFromCheckpoint(*init, TrpoTrainer::ValueInit::kKeep);
        if (before != static_cast<int>(kObservationSize)) {
          std::cout << "observation spec upgrade: " << before << " -> " << kObservationSize
                    << " observations (the new ones start with zero weights)\n";
        }
      } else {
        trainer->InitializeFrom(LoadBdmgModel(*init), TrpoTrainer::ValueInit::kReset);
      }
      std::cout << "stage " << stage_number << " starts from " << *init << "\n";
    }
  }

  const std::string csv_path = out + "/train.csv";
  const bool new_csv = !std::filesystem::exists(csv_path) || !args.Has("resume");
  std::ofstream csv(csv_path, new_csv ? std::ios::trunc : std::ios::app);
  if (!csv) throw std::runtime_error("cannot write " + csv_path);
  if (new_csv) {
    csv << "iteration,total_steps,mean_episode_return,mean_episode_length,episodes_finished,kl,"
           "entropy,value_loss,step_accepted,steps_per_second,seconds,assist\n";
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const auto save = [&] {
    trainer->SaveCheckpoint(out + "/checkpoint_latest.ckpt");
    trainer->ExportPolicyModel(out + "/policy_latest.policy");
    app::WriteRewardPlot({app::ReadRewardCurve(csv_path, "stage " + std::to_string(stage_number))},
                         out + "/reward.png", "BDMG training, stage " + std::to_string(stage_number));
  };
  std::cout << "stage " << stage_number << ": weights h " << stage.w_h << " f " << stage.w_f << " b "
            << stage.w_b << " s " << stage.w_s << ", gamma " << stage.gamma << ", friction "
            << stage.friction << "; until " << max_steps << " steps; out " << out << std::endl;
  if (adaptive) assist->store(args.Has("resume") ? LastAssist(csv_path, adaptive_start) : adaptive_start);
  while (trainer->total_steps() < max_steps && !g_interrupted.load()) {
    if (!adaptive) assist->store(assist_at(trainer->total_steps()));
    const IterationStats s = trainer->Iterate();
    const double eta = s.steps_per_second > 0 ? (max_steps - s.total_steps) / s.steps_per_second : 0;
    std::cout << "it " << trainer->iteration() << " steps " << s.total_steps << " return "
              << Fmt("%.3f", s.mean_episode_return) << " len " << Fmt("%.1f", s.mean_episode_length)
              << " kl " << Fmt("%.4f", s.kl) << " entropy " << Fmt("%.2f", s.entropy) << " steps/s "
              << Fmt("%.0f", s.steps_per_second) << " (rollout " << Fmt("%.1f", s.rollout_seconds) << " s of "
              << Fmt("%.1f", s.seconds) << " s) assist " << Fmt("%.2f", assist->load()) << " eta "
              << Fmt("%.0f", eta / 60) << " min" << std::endl;
    csv << trainer->iteration() << ',' << s.total_steps << ',' << s.mean_episode_return << ','
        << s.mean_episode_length << ',' << s.episodes_finished << ',' << s.kl << ',' << s.entropy
        << ',' << s.value_loss << ',' << s.step_accepted << ',' << s.steps_per_second << ','
        << s.seconds << ',' << assist->load() << '\n';
    csv.flush();
    if (args.Flag("profile")) {
      const double outside = s.seconds > 0 ? 100 * (1 - s.rollout_seconds / s.seconds) : 0;
      std::cout << "  profile wall/cpu s: rollout " << Fmt("%.3f", s.rollout_seconds) << "/"
                << Fmt("%.3f", s.rollout_cpu_seconds) << " advantage " << Fmt("%.3f", s.advantage_seconds)
                << "/" << Fmt("%.3f", s.advantage_cpu_seconds) << " policy step "
                << Fmt("%.3f", s.policy_step_seconds) << "/" << Fmt("%.3f", s.policy_step_cpu_seconds)
                << " value fit " << Fmt("%.3f", s.value_fit_seconds) << "/"
                << Fmt("%.3f", s.value_fit_cpu_seconds) << "; outside the rollout " << Fmt("%.1f", outside)
                << " %" << std::endl;
    }
    if (adaptive) {
      const double limit = trainer->config().max_episode_steps, len = s.mean_episode_length;
      double next = assist->load();
      if (len >= 0.4 * limit) next -= 0.005;
      if (len < 0.2 * limit) next += 0.005;
      assist->store(std::clamp(next, 0.0, adaptive_start));
    }
    if (trainer->iteration() % kSaveInterval == 0) save();
  }
  save();
  if (g_interrupted.load()) {
    // no final.policy: the stage is not finished, and the curriculum script resumes it
    std::cout << "interrupted; resume with --resume " << out << "/checkpoint_latest.ckpt" << std::endl;
    return 130;
  }
  trainer->ExportPolicyModel(out + "/final.policy");
  std::cout << "done; checkpoint " << out << "/checkpoint_latest.ckpt, policy " << out
            << "/final.policy" << std::endl;
  return 0;
}

}  // namespace exo::cli
