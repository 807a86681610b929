// exobalance-cli simulate --controller NAME [--protocol FILE] [--seconds S] [--seed N]
//   [--friction F] [--frames DIR] [--json] [--model FILE] [--phase P] [--bws SHARE]
//   [--wearer auto|reference|bdmg] [--cycles N] [--yield-on-overload]
// --yield-on-overload: see evaluate_command.cpp.

#include <iostream>

#include "app/cli/cli_args.h"
#include "app/cli/commands.h"
#include "app/cli/json_output.h"
#include "core/sim/exo_simulation.h"

namespace exo::cli {

int Simulate(const std::vector<std::string>& argv) {
  const Args args(argv, {"controller", "protocol", "seconds", "seed", "friction", "frames", "model",
                         "phase", "bws", "wearer", "cycles", "frame-every", "strength", "trajectory"},
                  {"json", "yield-on-overload"});
  app::SimulatedSessionOptions o;
  o.controller = args.String("controller", "position");
  o.yield_on_overload = args.Flag("yield-on-overload");
  o.model_path = args.Optional("model");
  o.wearer = WearerOption(args);
  if (auto p = args.Optional("protocol")) {
    try {
      o.protocol = Protocol::Load(*p);
    } catch (const std::exception& e) {
      throw UsageError(e.what());
    }
  }
  o.session.duration_s = args.Number("seconds", 10, 0.02, 14400);
  o.session.gait_cycles = static_cast<int>(args.Integer("cycles", 0, 0, 10000));
  if (args.Has("cycles") && !args.Has("seconds")) o.session.duration_s = 0;
  o.session.start_phase = args.Number("phase", 0, 0, 0.999999);
  o.seed = static_cast<uint64_t>(args.Integer("seed", 1, 0, 1LL << 62));
  o.sim.friction = args.Number("friction", SimConfig{}.friction, 0.05, 3.0);
  o.sim.body_weight_support = args.Number("bws", 0.0, 0.0, 0.5);
  o.sim.wearer.strength = StrengthOption(args, o.sim.wearer.strength);
  o.trajectory = TrajectoryOption(args);
  o.frames_dir = args.Optional("frames");
  o.frame_every = static_cast<int>(args.Integer("frame-every", 5, 1, 1000));
  app::SimulatedSessionResult r;
  try {
    auto gait = std::make_shared<const ReferenceGait>(ReferenceGait::LoadDeepMimic(DefaultGaitPath()));
    r = app::RunSimulatedSession(o, gait);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const nlohmann::json j = SessionJson(r, o.controller);
  if (args.Flag("json")) {
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "controller " << o.controller << ": " << j["outcome"].get<std::string>() << " after "
              << r.seconds_simulated << " s, distance " << r.metrics.distance_m << " m, CoP (foot "
              << "pressure) in 100 % support domain " << r.metrics.support_pct[4] << " %, cart-table "
              << "ZMP " << r.metrics.cart_table_support_pct[4] << " %, peak interaction force "
              << r.metrics.peak_force_n << " N, realtime factor " << j["realtime_factor"].get<double>()
              << "\n";
    if (!r.frames.empty()) std::cout << r.frames.size() << " frames in " << *o.frames_dir << "\n";
  }
  return 0;
}

}  // namespace exo::cli
