#include "core/learn/process_collector.h"

#include <chrono>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/learn/seed.h"

namespace exo {

CollectionStats CollectTransitions(ExoEnvironment& env, const PolicyModel& policy,
                                   const ReferenceGait& gait, const CollectionSettings& settings,
                                   DatasetSink& sink, const CollectionProgress& progress) {
  const DatasetRunInfo& run = settings.run;
  if ((settings.balance_samples > 0 && run.balance_period <= 0) ||
      (settings.compliance_samples > 0 && run.compliance_period <= 0) ||
      settings.balance_samples < 0 || settings.compliance_samples < 0) {
    throw std::invalid_argument(
        "CollectTransitions: " + std::to_string(settings.balance_samples) +
        " balance samples with period " + std::to_string(run.balance_period) + ", " +
        std::to_string(settings.compliance_samples) + " compliance samples with period " +
        std::to_string(run.compliance_period) + ": a wanted set needs a period > 0");
  }
  if (policy.ObservationSize() != static_cast<int>(env.ObservationSize()) ||
      policy.ActionSize() != static_cast<int>(env.ActionSize())) {
    throw std::runtime_error(
        "CollectTransitions: policy " + std::to_string(policy.ObservationSize()) + " -> " +
        std::to_string(policy.ActionSize()) + " does not fit the environment " +
        std::to_string(env.ObservationSize()) + " -> " + std::to_string(env.ActionSize()));
  }
  const auto t0 = std::chrono::steady_clock::now();
  CollectionStats stats;
  stats.run_id = sink.BeginRun(run);

  std::mt19937_64 rng(DeriveSeed({run.seed, 0}));
  const int obs = policy.ObservationSize(), act = policy.ActionSize();
  Eigen::VectorXf raw(obs), normalized(obs), action(act);
  Mlp::Workspace ws = policy.policy().MakeWorkspace();
  PolicyModel::Workspace act_ws = policy.MakeWorkspace();
  JointTargets targets;
  RobotState state;
  std::vector<ProcessSample> pending;
  pending.reserve(static_cast<std::size_t>(settings.flush_every));

  const auto offset = [&](int period) {
    return period > 0 ? std::uniform_int_distribution<int64_t>(0, period - 1)(rng) : 0;
  };
  const int64_t balance_offset = offset(run.balance_period);
  const int64_t compliance_offset = offset(run.compliance_period);
  const auto flush = [&] {
    if (pending.empty()) return;
    sink.Write(pending);
    pending.clear();
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (progress) progress(stats);
  };

  int64_t counter = 0;
  const auto done = [&] {
    return stats.balance_samples >= settings.balance_samples &&
           stats.compliance_samples >= settings.compliance_samples;
  };
  while (!done() && (settings.max_steps <= 0 || stats.steps < settings.max_steps)) {
    const int64_t episode = stats.episodes++;
    env.Reset(DeriveSeed({run.seed, 1, static_cast<uint64_t>(episode)}), raw.data());
    for (int32_t t = 0;; ++t) {
      uint32_t sets = 0;
      if (stats.balance_samples < settings.balance_samples &&
          (counter + balance_offset) % run.balance_period == 0) {
        sets |= kBalanceSet;
      }
      if (stats.compliance_samples < settings.compliance_samples &&
          (counter + compliance_offset) % run.compliance_period == 0) {
        sets |= kComplianceSet;
      }
      ++counter;
      ExoSimulation& sim = env.Simulation();
      if (run.stochastic) {
        policy.normalizer().Normalize(raw.data(), normalized.data());
        policy.policy().Sample(normalized, rng, ws, action);
      } else {
        action = policy.Act(raw.data(), act_ws);
      }
      ProcessSample s;
      if (sets != 0) {
        sim.FillState(&state);
        ActionToTargets(sim.Reference(), action.data(), &targets);
        std::array<double, kExoJointCount> x;
        for (std::size_t e = 0; e < kExoJointCount; ++e) x[e] = targets.q[kExoJointIndex[e]];
        FillRecognizerInput(state, x, gait, &s.input);
        s.episode = episode;
        s.step = t;
        s.sets = sets;
        s.time_s = sim.Time();
        s.phase = sim.Phase();
      }
      const StepResult r = env.Step(action.data(), raw.data());
      ++stats.steps;
      const bool non_finite = r.terminated && !sim.Fallen();
      if (non_finite) ++stats.non_finite_steps;
      if (sets != 0 && !non_finite) {
        s.balanced_next = sim.Balance().balanced;
        s.force_next_n = sim.Interaction().Magnitude();
        s.force_leg_next = sim.Interaction().Leg();
        s.fallen_next = sim.Fallen();
        ++stats.samples;
        if (sets & kBalanceSet) {
          ++stats.balance_samples;
          stats.imbalance_next += s.ImbalanceNext() ? 1 : 0;
        }
        if (sets & kComplianceSet) {
          ++stats.compliance_samples;
          stats.overload_next += s.OverloadNext() ? 1 : 0;
        }
        pending.push_back(s);
        if (static_cast<int>(pending.size()) >= settings.flush_every) flush();
      }
      if (r.terminated || r.truncated || done() ||
          (settings.max_steps > 0 && stats.steps >= settings.max_steps)) {
        break;
      }
    }
  }
  flush();
  sink.Flush();
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return stats;
}

}  // namespace exo
