// learned-gait [--model FILE] [--episodes N] [--seconds S] [--seed N] [--bins B]
//   [--settle S] [--out FILE]
// Position control's trajectory (paper §6.2: "based on the physiological gait trajectory
// obtained when training the BDMG"): the BDMG walks unperturbed on flat ground from seeded
// random start phases, and the exo joints' angles are averaged per phase bin (their velocities
// by central differences). The first --settle seconds of each walk (the start from the clip's
// pose) and walks that fall are left out. Writes the JSON of core/gait/exo_trajectory.h with
// its provenance (default resources/gait/learned_exo_gait.json).

#include <iostream>
#include <random>
#include <sstream>

#include "app/cli/cli_args.h"
#include "app/cli/commands.h"
#include "app/wiring/simulated_session.h"
#include "core/gait/exo_trajectory.h"
#include "core/sim/mujoco_handles.h"

namespace exo::cli {

int LearnedGait(const std::vector<std::string>& argv) {
  const Args args(argv, {"model", "episodes", "seconds", "seed", "bins", "settle", "out"}, {});
  const int episodes = static_cast<int>(args.Integer("episodes", 20, 1, 1000));
  const double seconds = args.Number("seconds", 20, 2, 600);
  const double settle = args.Number("settle", 2, 0, seconds - 1);
  const uint64_t seed = static_cast<uint64_t>(args.Integer("seed", 7, 0, 1LL << 62));
  const auto bins = static_cast<std::size_t>(args.Integer("bins", 100, 8, 10000));
  const std::string out = args.String("out", DefaultLearnedGaitPath());
  auto gait = std::make_shared<const ReferenceGait>(ReferenceGait::LoadDeepMimic(DefaultGaitPath()));

  app::SimulatedSessionOptions o;
  o.controller = "bdmg";
  o.model_path = args.Optional("model");
  o.session.duration_s = seconds;
  o.keep_samples = true;
  ExoTrajectoryBuilder builder(bins);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> phase(0, 1);
  int falls = 0;
  for (int e = 0; e < episodes; ++e) {
    o.session.start_phase = std::min(phase(rng), 0.999999);
    const app::SimulatedSessionResult r = app::RunSimulatedSession(o, gait);
    if (r.fell) {
      ++falls;
      continue;
    }
    for (const Sample& s : r.samples) {
      if (s.time_s >= settle) builder.Add(s.phase, s.q);
    }
  }
  if (falls == episodes) throw std::runtime_error("every walk fell; no learned gait");
  std::ostringstream provenance;
  provenance << "exobalance-lab learned-gait: the BDMG '"
             << o.model_path.value_or("models/bdmg/bdmg.policy") << "' on flat ground, "
             << episodes - falls << " walks of " << seconds << " s (first " << settle
             << " s left out; " << falls << " fell and were left out), seed " << seed << ", "
             << bins << " phase bins, default wearer strength "
             << 100 * o.sim.wearer.strength << " %";
  builder.Build(provenance.str(), gait->CycleDuration()).Save(out);
  std::cout << "learned gait: " << out << " (" << provenance.str() << "; fewest samples in a bin "
            << builder.FewestSamples() << ")\n";
  return 0;
}

}  // namespace exo::cli
