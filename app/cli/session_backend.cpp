#include "app/cli/session_backend.h"

#include <QCoreApplication>
#include <QLoggingCategory>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "app/wiring/simulated_session.h"
#include "core/hw/can_backend.h"

namespace exo::cli {
namespace {

std::string DefaultHwConfigPath() { return std::string(EXO_RESOURCE_DIR) + "/hw/exo_drives.json"; }

void PushToSinks(const std::vector<SampleSink*>& sinks, const SessionEvent& e) {
  for (SampleSink* s : sinks) {
    s->PushEvent(e);
  }
}

// the events the runner did not take: it holds and ends without draining the backend
void DrainBackendEvents(hw::CanBackend& backend, const std::vector<SampleSink*>& sinks) {
  SessionEvent buf[64];
  for (std::size_t n; (n = backend.TakeEvents(buf, 64)) > 0;) {
    for (std::size_t i = 0; i < n; ++i) {
      PushToSinks(sinks, buf[i]);
    }
  }
}

// --backend can: the exoskeleton's drives over CAN (or exobalance-drive-sim on virtualcan)
RunResult RunCanSession(const BackendChoice& b, const RunRequest& r,
                        std::shared_ptr<const ReferenceGait> gait, std::vector<SampleSink*> sinks) {
  // CanBus needs a QCoreApplication (its I/O thread runs a Qt event loop); the CLI has none
  std::unique_ptr<QCoreApplication> qt;
  if (QCoreApplication::instance() == nullptr) {
    static int argc = 1;
    static char name[] = "exobalance-cli";
    static char* argv[] = {name, nullptr};
    qt = std::make_unique<QCoreApplication>(argc, argv);
    QLoggingCategory::setFilterRules("qt.canbus.plugins.virtualcan.info=false");
  }
  if (r.protocol) {
    std::cerr << "note: on --backend can the protocol '" << r.protocol->name
              << "' is recorded with the session; its perturbations are applied by the "
                 "therapist or by exobalance-drive-sim --protocol, not by the CLI\n";
  }
  app::ControllerSet controllers = app::MakeControllers(r.controller, r.model_path, r.wearer);
  hw::HwConfig config = hw::LoadHwConfig(b.hw_config);
  hw::CanBackendOptions o;
  o.plugin = b.can_plugin;
  o.interface = b.can_interface;
  o.control_period_s = SimConfig{}.control_dt;  // the controllers' rate, as in simulation
  o.gait = gait;
  o.start_phase = r.session.start_phase;
  hw::CanBackend backend(std::move(config), o);
  backend.Connect();  // boot + enable, before the session clock starts
  for (const SessionEvent& e : backend.TakeSetupLog()) {
    PushToSinks(sinks, e);
  }

  SessionConfig session = r.session;
  session.realtime = true;  // hardware runs on the wall clock, never in batch mode
  const double duration =
      session.duration_s > 0 ? session.duration_s : session.gait_cycles * gait->CycleDuration();
  const double rate = 1.0 / backend.ControlPeriod();
  MetricsAccumulator metrics(MetricsAccumulator::CapacityFor(duration, rate));
  SessionRunner runner(session, backend, *controllers.wearer, *controllers.controller, gait, sinks,
                       &metrics);
  const uint64_t syncs_before = backend.Master().LatestActuals().sync_count;
  const auto t0 = std::chrono::steady_clock::now();
  RunResult result;
  result.outcome = runner.Run();
  const uint64_t syncs = backend.Master().LatestActuals().sync_count - syncs_before;
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const SessionSnapshot snap = runner.Snapshot();
  result.seconds = snap.sample.time_s + backend.ControlPeriod();
  result.metrics = metrics.Finish();
  DrainBackendEvents(backend, sinks);
  const bool released = backend.Shutdown();
  DrainBackendEvents(backend, sinks);
  const hw::CanBusStats bus = backend.BusStats();
  const hw::FrameAuditStats audit = backend.AuditStats();
  std::fprintf(stderr,
               "can: %s, control %.1f Hz (%llu ticks, %llu overruns), SYNC %.1f Hz (period %.0f "
               "ms); frames rx %llu, tx %llu, tx failed %llu, unexpected %llu; drives %s\n",
               backend.Describe().c_str(), snap.ticks / result.wall_seconds,
               static_cast<unsigned long long>(snap.ticks),
               static_cast<unsigned long long>(snap.overruns), syncs / result.wall_seconds,
               1000 * std::chrono::duration<double>(backend.Config().bus.sync_period).count(),
               static_cast<unsigned long long>(bus.rx_frames),
               static_cast<unsigned long long>(bus.tx_frames),
               static_cast<unsigned long long>(bus.tx_failed),
               static_cast<unsigned long long>(audit.Anomalies()),
               released ? "released" : "NOT released in time");
  return result;
}

}  // namespace

BackendChoice ChooseBackend(const Args& args) {
  BackendChoice b;
  b.name = args.String("backend", "sim");
  const bool can_options =
      args.Has("can-plugin") || args.Has("can-interface") || args.Has("hw-config");
  if (b.name == "sim") {
    if (can_options) {
      throw UsageError("--can-plugin, --can-interface and --hw-config need --backend can");
    }
    b.mode = SessionMode::kSimulation;
    return b;
  }
  if (b.name == "can") {
    b.mode = SessionMode::kHardware;
    b.hw_config = args.String("hw-config", DefaultHwConfigPath());
    try {
      const hw::HwConfig config = hw::LoadHwConfig(b.hw_config);
      b.can_plugin = args.String("can-plugin", config.bus.plugin);
      b.can_interface = args.String("can-interface", config.bus.interface);
      hw::CanBackendOptions o;
      o.control_period_s = SimConfig{}.control_dt;
      hw::CanBackend check(config, o);  // the control period fits the SYNC period
    } catch (const std::exception& e) {
      throw UsageError(std::string("--hw-config: ") + e.what());
    }
    if (b.can_plugin.empty() || b.can_interface.empty()) {
      throw UsageError("--can-plugin and --can-interface must not be empty");
    }
    return b;
  }
  throw UsageError("--backend '" + b.name + "' is not available; known: sim, can");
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
  if (backend.name == "can") {
    return RunCanSession(backend, r, std::move(gait), std::move(sinks));
  }
  throw UsageError("--backend '" + backend.name + "' is not available");
}

}  // namespace exo::cli
