// exobalance-lab evaluate --controller NAME [--model FILE] [--episodes N] [--seconds S]
//   [--seed N] [--friction F] [--wearer W] [--protocol FILE] [--compliance-at S]
//   [--compliance-phases N] [--assist A] [--bws SHARE] [--yield-on-overload] [--json]
// --yield-on-overload: the optimal controller commands the loaded joint to the wearer's aim on a
// predicted overload (OptimalGaitOptions::yield_on_overload; not the paper's method).
// --protocol FILE: every episode runs under this perturbation protocol (protocol draws seeded by
// --seed and the episode number), and the JSON gains "protocol": the per-episode peak strap
// force's median, 90th percentile and maximum, and how many episodes went above the 180 N
// safety threshold. Eight hand-picked runs of a protocol hardly separate two controllers: the
// walk is chaotic, and a small change flips a run between falling and not.
// --assist A: the training assist at strength A (SimConfig::assist), to see how far a policy is
// from walking alone; never part of a figure (default 0).
// --bws SHARE: body-weight support, an upward force at the pelvis of SHARE × m g in every episode
// (SimConfig::body_weight_support, [0, 0.5]; default 0), as in simulate and session run.
// Deterministic controller, episodes from seeded random initial phases on flat ground, plus the
// compliance check of §5.3 (resources/protocols/compliance_check.json: 40 N on the right thigh)
// from phase 0 ("compliance"), and the same check from N evenly spaced start phases
// (--compliance-phases, default 8; "compliance_trials"). A time to below 10 N is counted within
// the 3 s of the force curve; null if it takes longer. Two means: over the trials that got below
// 10 N, and over all trials with the others counted as 3 s ("mean_time_censored_3s_s"), which
// compares policies that succeed in different numbers of trials. Per trial also the peak force
// of its 3 s and whether the walk fell ("peak_force_n", "fell"): a trial that never gets below
// 10 N has usually saturated at f_max, the swing having carried the thigh away from the aim.

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include "app/cli/cli_args.h"
#include "app/cli/commands.h"
#include "app/cli/json_output.h"
#include "core/control/recognizer_input.h"
#include "core/install/data_dirs.h"
#include "core/sim/exo_simulation.h"

namespace exo::cli {
namespace {

struct Pooled {
  double samples = 0, falls = 0, distance = 0, speed = 0, cycles = 0, seconds = 0;
  double safety_stops = 0;  // episodes the safety supervisor ended (a fault, not a fall)
  std::array<double, 5> support{}, cart_table_support{};  // Table 11 (CoP); cart-table ZMP
  std::array<double, 4> tracking{};
  int falls_with_b0 = 0;
  double b0_samples_upright = 0, samples_upright = 0;
  // of the episodes that fell: the samples before kFallWindowS (walking, not falling)
  double b0_samples_before_fall = 0, samples_before_fall = 0;
};

// The window before a fall in which b must have been 0 (DESIGN.md "b must carry information"), s;
// the samples before it are the walking before the fall.
constexpr double kFallWindowS = 1.0;

// b = 0 in at least one sample of the last kFallWindowS before the fall
bool BZeroBeforeFall(const std::vector<Sample>& s) {
  if (s.empty()) return false;
  const double t_fall = s.back().time_s;
  for (auto it = s.rbegin(); it != s.rend() && it->time_s >= t_fall - kFallWindowS; ++it) {
    if (!it->balanced()) return true;
  }
  return false;
}

// One §5.3 compliance trial: the 40 N of resources/protocols/compliance_check.json on the right
// thigh at `at_s`, from `phase`; the force curve over 3 s, its peak, and when it first fell
// below 10 N.
struct ComplianceTrial {
  double applied_at_s = -1, time_to_below_s = -1;  // -1: never
  double peak_force_n = 0;                         // over the curve's 3 s
  bool fell = false;
  nlohmann::json curve = nlohmann::json::array();  // [time s, force N]
};

// `c` carries the compliance protocol, its event moved to `at_s`.
ComplianceTrial RunComplianceTrial(app::SimulatedSessionOptions c, std::shared_ptr<const ReferenceGait> gait,
                                   double phase, double at_s) {
  c.session.start_phase = phase;
  c.session.duration_s = std::min(c.session.duration_s, at_s + 4.0);
  const app::SimulatedSessionResult r = app::RunSimulatedSession(c, std::move(gait));
  ComplianceTrial t;
  t.fell = r.fell;
  double below = -1;
  for (const Sample& s : r.samples) {
    if (t.applied_at_s < 0 && (s.flags & kSamplePerturbed)) t.applied_at_s = s.time_s;
    if (t.applied_at_s < 0) continue;
    if (s.time_s <= t.applied_at_s + 3.0) {
      t.curve.push_back({s.time_s, s.force_n});
      t.peak_force_n = std::max(t.peak_force_n, s.force_n);
    }
    if (below < 0 && s.time_s > t.applied_at_s && s.force_n < 10.0) below = s.time_s;
  }
  if (t.applied_at_s >= 0 && below >= 0 && below <= t.applied_at_s + 3.0) t.time_to_below_s = below - t.applied_at_s;
  return t;
}

// The paper's Experiment 2: under the optimal controller the force "remained within 205 N" (§6), N:
// the figure each controller's episodes are counted against.
constexpr double kExperiment2PeakN = 205;

// {"median", "p90", "max"} of per-episode values (nearest rank)
nlohmann::json Quantiles(std::vector<double> v) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) { return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)]; };
  return {{"median", at(0.5)}, {"p90", at(0.9)}, {"max", v.back()}};
}

nlohmann::json TimeJson(double t) { return t >= 0 ? nlohmann::json(t) : nlohmann::json(); }

}  // namespace

int Evaluate(const std::vector<std::string>& argv) {
  const Args args(argv, {"controller", "model", "episodes", "seconds", "seed", "friction", "wearer", "protocol",
                   "compliance-at", "compliance-phases", "assist", "bws", "strength", "trajectory"},
                  {"json", "yield-on-overload"});
  const int episodes = static_cast<int>(args.Integer("episodes", 20, 1, 10000));
  const uint64_t seed = static_cast<uint64_t>(args.Integer("seed", 1, 0, 1LL << 62));
  // the compliance check's options are read before any episode runs: a bad value costs nothing
  const double compliance_at = args.Number("compliance-at", 2.0, 0.1, 5.0);
  const int phases = static_cast<int>(args.Integer("compliance-phases", 8, 1, 1000));
  app::SimulatedSessionOptions o;
  o.controller = args.String("controller", "bdmg");
  o.model_path = args.Optional("model");
  o.wearer = WearerOption(args);
  o.session.duration_s = args.Number("seconds", 20, 0.1, 3600);
  o.sim.friction = args.Number("friction", SimConfig{}.friction, 0.05, 3.0);
  o.sim.assist.strength = args.Number("assist", 0.0, 0.0, 1.0);
  o.sim.body_weight_support = args.Number("bws", 0.0, 0.0, 0.5);
  o.sim.wearer.strength = StrengthOption(args, o.sim.wearer.strength);
  o.trajectory = TrajectoryOption(args);
  o.keep_samples = true;
  o.yield_on_overload = args.Flag("yield-on-overload");
  const std::optional<std::string> protocol_file = args.Optional("protocol");
  if (protocol_file) {
    try {
      o.protocol = Protocol::Load(*protocol_file);
    } catch (const std::exception& e) {
      throw UsageError(e.what());
    }
  }
  auto gait = std::make_shared<const ReferenceGait>(ReferenceGait::LoadDeepMimic(DefaultGaitPath()));

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> phase(0, 1);
  Pooled p;
  nlohmann::json per_episode = nlohmann::json::array();
  std::vector<double> peaks, wearer_peaks;  // per episode: strap force, wearer's cuff force
  try {
    for (int e = 0; e < episodes; ++e) {
      o.session.start_phase = std::min(phase(rng), 0.999999);
      o.seed = seed + static_cast<uint64_t>(e);
      const app::SimulatedSessionResult r = app::RunSimulatedSession(o, gait);
      const SessionMetrics& m = r.metrics;
      const double n = static_cast<double>(m.samples);
      p.samples += n;
      p.falls += r.fell ? 1 : 0;
      p.safety_stops += r.outcome == SessionOutcome::kFault ? 1 : 0;
      p.distance += m.distance_m;
      p.speed += m.mean_speed_mps;
      p.cycles += r.touchdowns;
      p.seconds += r.seconds_simulated;
      for (int k = 0; k < 5; ++k) p.support[k] += m.support_pct[k] * n;
      for (int k = 0; k < 5; ++k) p.cart_table_support[k] += m.cart_table_support_pct[k] * n;
      for (int k = 0; k < 4; ++k) p.tracking[k] += m.tracking_error_rad[k] * n;
      if (r.fell) {
        p.falls_with_b0 += BZeroBeforeFall(r.samples) ? 1 : 0;
        const double walking_until_s = r.samples.empty() ? 0 : r.samples.back().time_s - kFallWindowS;
        for (const Sample& s : r.samples) {
          if (s.time_s >= walking_until_s) break;
          p.b0_samples_before_fall += s.balanced() ? 0 : 1;
          p.samples_before_fall += 1;
        }
      } else {
        for (const Sample& s : r.samples) p.b0_samples_upright += s.balanced() ? 0 : 1;
        p.samples_upright += n;
      }
      per_episode.push_back({{"start_phase", o.session.start_phase}, {"fell", r.fell},
                             {"outcome", SessionOutcomeName(r.outcome)},
                             {"seconds", r.seconds_simulated}, {"distance_m", m.distance_m},
                             {"peak_force_n", m.peak_force_n},
                             {"peak_wearer_force_n", m.peak_wearer_force_n}});
      peaks.push_back(m.peak_force_n);
      wearer_peaks.push_back(m.peak_wearer_force_n);
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  nlohmann::json j;
  j["controller"] = o.controller;
  j["episodes"] = episodes;
  j["seconds_per_episode"] = o.session.duration_s;
  j["seed"] = seed;
  j["assist"] = o.sim.assist.strength;
  j["wearer_strength_pct"] = 100 * o.sim.wearer.strength;
  j["trajectory"] = o.trajectory == app::TrajectoryChoice::kLearned ? "learned" : "clip";
  j["fall_rate"] = p.falls / episodes;
  j["safety_stop_rate"] = p.safety_stops / episodes;
  j["mean_distance_m"] = p.distance / episodes;
  j["mean_speed_mps"] = p.speed / episodes;
  j["gait_cycles_mean"] = p.cycles / episodes;
  j["mean_seconds_upright"] = p.seconds / episodes;
  std::array<double, 5> support, cart_table_support;
  std::array<double, 4> tracking;
  for (int k = 0; k < 5; ++k) support[k] = p.samples > 0 ? p.support[k] / p.samples : 0;
  for (int k = 0; k < 5; ++k) {
    cart_table_support[k] = p.samples > 0 ? p.cart_table_support[k] / p.samples : 0;
  }
  for (int k = 0; k < 4; ++k) tracking[k] = p.samples > 0 ? p.tracking[k] / p.samples : 0;
  j["zmp_support_pct"] = SupportJson(support);  // Table 11: the CoP of the sole pressure
  j["cart_table_zmp_support_pct"] = SupportJson(cart_table_support);
  j["tracking_error_rad"] = PerJointJson(tracking);
  j["b_information"] = {
      {"falls", static_cast<int>(p.falls)},
      // over the falls; null when there was none
      {"falls_with_b0_in_last_second_pct", p.falls > 0 ? nlohmann::json(100.0 * p.falls_with_b0 / p.falls)
                                                       : nlohmann::json()},
      // over the episodes that stayed up; null when none did (no steady walk to measure)
      {"b0_share_upright_pct", p.samples_upright > 0 ? nlohmann::json(100.0 * p.b0_samples_upright / p.samples_upright)
                                                     : nlohmann::json()},
      {"upright_samples", static_cast<int64_t>(p.samples_upright)},
      // of the episodes that fell, before their last second; null when there was no such sample
      {"b0_share_before_last_second_pct",
       p.samples_before_fall > 0 ? nlohmann::json(100.0 * p.b0_samples_before_fall / p.samples_before_fall)
                                 : nlohmann::json()},
      {"samples_before_last_second", static_cast<int64_t>(p.samples_before_fall)}};
  j["per_episode"] = per_episode;
  // the cuffs' share of the wearer's own torque, per episode's peak: the conflict between the
  // wearer and a controller that does not follow it (§6.2, Test 1)
  j["peak_wearer_force_n"] = Quantiles(wearer_peaks);
  if (o.protocol) {
    j["protocol"] = {{"name", o.protocol->name},
                     {"file", *protocol_file},
                     {"peak_force_n", Quantiles(peaks)},
                     {"episodes_above_safety_threshold",
                      std::count_if(peaks.begin(), peaks.end(), [](double f) { return f > kForceSafetyThresholdN; })},
                     {"episodes_above_205_n",
                      std::count_if(peaks.begin(), peaks.end(), [](double f) { return f > kExperiment2PeakN; })}};
  }

  // §5.3 compliance check: 40 N at 2 s (--compliance-at) on the right thigh, from phase 0; an
  // earlier instant compares policies that do not stay up for 2 s
  app::SimulatedSessionOptions c = o;
  c.protocol = Protocol::Load(exo::ResourceDir() + "/protocols/compliance_check.json");
  c.protocol->events.at(0).at_lo_s = c.protocol->events.at(0).at_hi_s = compliance_at;
  const ComplianceTrial check = RunComplianceTrial(c, gait, 0.0, compliance_at);
  j["compliance"] = {{"initial_force_n", 40.0},
                     {"leg", "right_thigh"},
                     {"applied_at_s", check.applied_at_s},
                     {"fell", check.fell},
                     {"time_to_below_10n_s", TimeJson(check.time_to_below_s)},
                     {"force_curve", check.curve}};
  // one trial depends on where in the gait the force lands: the same check from N phases
  nlohmann::json times = nlohmann::json::array(), trial_peaks = nlohmann::json::array(),
                 trial_fell = nlohmann::json::array();
  int met = 0;
  double sum = 0;
  for (int k = 0; k < phases; ++k) {
    const ComplianceTrial t = RunComplianceTrial(c, gait, static_cast<double>(k) / phases, compliance_at);
    times.push_back(TimeJson(t.time_to_below_s));
    trial_peaks.push_back(t.peak_force_n);
    trial_fell.push_back(t.fell);
    if (t.time_to_below_s >= 0) {
      ++met;
      sum += t.time_to_below_s;
    }
  }
  j["compliance_trials"] = {{"start_phases", phases},
                            {"below_10n_within_3s", met},
                            {"mean_time_to_below_10n_s", met > 0 ? nlohmann::json(sum / met) : nlohmann::json()},
                            {"mean_time_censored_3s_s", (sum + 3.0 * (phases - met)) / phases},
                            {"time_to_below_10n_s", times},
                            {"peak_force_n", trial_peaks},
                            {"fell", trial_fell}};
  if (args.Flag("json")) {
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "controller " << o.controller << ", " << episodes << " episodes of "
              << o.session.duration_s << " s: fall rate " << j["fall_rate"].get<double>()
              << ", mean speed " << j["mean_speed_mps"].get<double>() << " m/s, ZMP in 100 % domain "
              << support[4] << " %, tracking error (rad) rh " << tracking[0] << " lh " << tracking[1]
              << " rk " << tracking[2] << " lk " << tracking[3] << "; compliance: below 10 N after "
              << j["compliance"]["time_to_below_10n_s"].dump() << " s\n";
  }
  return 0;
}

}  // namespace exo::cli
