#include "app/cli/session_backend.h"

#include "app/wiring/simulated_session.h"

namespace exo::cli {

BackendChoice ChooseBackend(const Args& args) {
  BackendChoice b;
  b.name = args.String("backend", "sim");
  if (b.name == "sim") {
    b.mode = SessionMode::kSimulation;
    return b;
  }
  throw UsageError("--backend '" + b.name + "' is not available; known: sim");
}

RunResult RunOnBackend(const BackendChoice& backend, const RunRequest& r,
                       std::shared_ptr<const ReferenceGait> gait, std::vector<SampleSink*> sinks) {
  RunResult result;
  if (backend.name == "sim") {
    app::SimulatedSessionOptions o;
    o.controller = r.controller;
    o.model_path = r.model_path;
    o.wearer = r.wearer;
    o.protocol = r.protocol;
    o.session = r.session;
    o.sim.friction = r.friction;
    o.sim.body_weight_support = r.body_weight_support;
    o.seed = r.seed;
    o.sinks = std::move(sinks);
    const app::SimulatedSessionResult s = app::RunSimulatedSession(o, std::move(gait));
    result.outcome = s.outcome;
    result.metrics = s.metrics;
    result.seconds = s.seconds_simulated;
    result.wall_seconds = s.wall_seconds;
    return result;
  }
  throw UsageError("--backend '" + backend.name + "' is not available");
}

}  // namespace exo::cli
