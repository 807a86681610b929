// The CAN cycle with a controller in the loop, over Qt's virtualcan plugin (real frames through
// QCanBusDevice, loopback TCP), in one process: the CanBackend's master on one bus, the four
// simulated drives and six sensor nodes on another, a probe on the drives' bus timestamping
// what arrives there. The SessionRunner ticks the controller at its own rate (50 Hz) on its
// own thread while the master's I/O thread runs SYNC + PDOs at the configured SYNC period.
// Controller: the BDMG (controller and wearer model) with a deployment-sized policy
// (112-512-512-60, random weights, untrained output gain): the cost of the optimal
// controller's dominant network, as no trained optimal controller is committed yet.
//
// Figures to reach (issue, part "Figures"):
//  - CAN cycle >= 500 Hz at a 2 ms SYNC period with the controller at its own rate;
//  - tick-to-frame latency (Apply in the control tick -> the RPDO carrying that target
//    arriving at the drives' bus) and jitter, p50/p99;
//  - heartbeat loss detected within 300 ms, quick stop within one control period after.
// Run: `build/bench/can_cycle_bench` (both SYNC periods: 2 ms and the shipped 20 ms).
// Measured 2026-12-13 here (2 cores shared with a 2-thread training job at the same priority
// and other builds, load 7.5-8; Release; two runs):
//  2 ms SYNC:  SYNC 478-484 Hz on the drives' bus (interval p50 1.7-1.9 ms, p99 9-10 ms; the
//              master never drifts but drops cycles after being descheduled > 5 periods),
//              controller 50.1 Hz, 0 overruns; tick-to-frame p50 1.4-2.9 ms, p99 12-15 ms.
//              (3 s CLI sessions through exobalance-drive-sim measured 492-498 Hz.)
//  20 ms SYNC: SYNC 50.0-50.1 Hz, controller 50.1 Hz; tick-to-frame p50 1-8.6 ms, p99 11-21 ms
//              (the tick is not phase-locked to SYNC: up to one SYNC period of wait).
//  Heartbeat loss (5 runs each): detected 183-198 ms (p50), <= 229 ms (max) after the drive
//  stopped; the control tick sees it <= 16.6 ms later (< one 20 ms period), Hold() 0.02-0.05 ms
//  after that; drives in Quick stop active <= 9.7 ms after the hold at 2 ms SYNC (two SYNC
//  periods: request -> RPDO -> applied), <= 38 ms at 20 ms SYNC. Detection -> quick stop of
//  the drives: p50 16 ms, max 19.4 ms at 2 ms SYNC; p50 48 ms, max 49 ms at 20 ms SYNC.

#include <benchmark/benchmark.h>

#include <QCoreApplication>
#include <QLoggingCategory>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include "core/control/bdmg_controller.h"
#include "core/hw/can_backend.h"
#include "core/hw/cob_id.h"
#include "core/hw/drive_node.h"
#include "core/hw/sensor_node.h"
#include "core/session/session_runner.h"
#include "tests/core/hw/virtual_can.h"

namespace exo::hw {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

std::string g_interface;  // the hub's port, opened in main

HwConfig Config(int sync_ms) {
  HwConfig c = LoadHwConfig(std::string(EXO_RESOURCE_DIR) + "/hw/exo_drives.json");
  c.bus.plugin = "virtualcan";
  c.bus.interface = g_interface;
  c.bus.sync_period = std::chrono::milliseconds(sync_ms);
  return c;
}

std::shared_ptr<const ReferenceGait> Gait() {
  static auto gait = std::make_shared<const ReferenceGait>(
      ReferenceGait::LoadDeepMimic(std::string(EXO_RESOURCE_DIR) + "/gait/humanoid3d_walk.txt"));
  return gait;
}

std::shared_ptr<BdmgPolicy> DeploymentPolicy() {
  std::mt19937_64 rng(1);
  GaussianPolicy policy(112, 60, GaussianPolicy::Options{}, rng);
  RunningNormalizer normalizer(112);
  normalizer.Update(Eigen::MatrixXf::Random(112, 100));
  return std::make_shared<BdmgPolicy>(
      std::make_shared<const PolicyModel>(1, std::move(policy), std::move(normalizer)));
}

// on the drives' bus: arrival times of SYNC and of node 1's RPDO1 target (right hip)
class Probe final : public CanParticipant {
 public:
  explicit Probe(const HwConfig& c) : node_(c.drives[0].node_id) {
    syncs_.reserve(100000);
    targets_.reserve(100000);
  }
  void OnStart(BusTime, CanFrameSink&) override {}
  void Poll(BusTime, CanFrameSink&) override {}
  void OnFrame(const CanFrame& f, BusTime now, CanFrameSink&) override {
    std::lock_guard lock(mutex_);
    if (f.id == kCobSync && syncs_.size() < syncs_.capacity()) {
      syncs_.push_back(now);
    } else if (f.id == RpdoCobId(0, node_) && f.len >= 6 && targets_.size() < targets_.capacity()) {
      // csp_standard RPDO1: controlword u16, target position i32
      targets_.push_back({now, static_cast<int32_t>(GetU32(&f.data[2]))});
    }
  }
  struct Target {
    BusTime at;
    int32_t counts;
  };
  std::vector<BusTime> Syncs() {
    std::lock_guard lock(mutex_);
    return syncs_;
  }
  std::vector<Target> Targets() {
    std::lock_guard lock(mutex_);
    return targets_;
  }

 private:
  uint8_t node_;
  std::mutex mutex_;
  std::vector<BusTime> syncs_;
  std::vector<Target> targets_;
};

// records when each tick's command left the control thread
class TimedBackend final : public Backend {
 public:
  explicit TimedBackend(CanBackend& inner) : inner_(inner) { applied_.reserve(100000); }
  std::string_view Name() const override { return inner_.Name(); }
  double ControlPeriod() const override { return inner_.ControlPeriod(); }
  bool SimulatesTime() const override { return false; }
  BackendStatus Read(RobotState* s) noexcept override { return inner_.Read(s); }
  BackendStatus Apply(const JointTargets& t) noexcept override {
    const double q = std::clamp(t.q[kExoJointIndex[0]], inner_.Config().drives[0].position_min_rad,
                                inner_.Config().drives[0].position_max_rad);
    if (applied_.size() < applied_.capacity()) {
      applied_.push_back({BusClock::now(), inner_.Config().drives[0].PositionToCounts(q)});
    }
    return inner_.Apply(t);
  }
  void Hold() noexcept override { inner_.Hold(); }
  BackendHealth Health() const noexcept override { return inner_.Health(); }
  std::size_t TakeEvents(SessionEvent* out, std::size_t max) noexcept override {
    return inner_.TakeEvents(out, max);
  }
  std::vector<Probe::Target> applied_;

 private:
  CanBackend& inner_;
};

struct Rig {
  HwConfig config;
  std::vector<std::unique_ptr<DriveNode>> drives;
  std::vector<std::unique_ptr<SensorNode>> sensors;
  Probe probe;
  std::unique_ptr<CanBus> sim_bus;
  std::unique_ptr<CanBackend> backend;

  explicit Rig(int sync_ms) : config(Config(sync_ms)), probe(config) {
    std::vector<CanParticipant*> parts;
    const GaitState start = Gait()->At(0);  // the drives stand where the session begins
    for (std::size_t j = 0; j < kExoJointCount; ++j) {
      const JointDriveConfig& d = config.drives[j];
      DriveNodeParams p = DriveNodeParams::FromConfig(d);
      p.initial_position_counts = d.PositionToCounts(start.q[kExoJointIndex[j]]);
      drives.push_back(std::make_unique<DriveNode>(p));
      parts.push_back(drives.back().get());
    }
    for (const SensorNodeConfig& s : config.sensors) {
      sensors.push_back(std::make_unique<SensorNode>(s));
      parts.push_back(sensors.back().get());
    }
    parts.push_back(&probe);
    sim_bus = std::make_unique<CanBus>(CanBusOptions::FromSettings(config.bus), parts);
    CanBackendOptions o;
    o.control_period_s = 0.02;  // the controllers' rate
    o.gait = Gait();
    backend = std::make_unique<CanBackend>(config, o);
    backend->Connect();
  }
  ~Rig() {
    backend.reset();
    sim_bus.reset();
  }
};

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t i =
      std::min(v.size() - 1, static_cast<std::size_t>(p / 100.0 * (v.size() - 1) + 0.5));
  return v[i];
}

double Us(BusClock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

void BM_CanCycleWithController(benchmark::State& state) {
  const int sync_ms = static_cast<int>(state.range(0));
  const double seconds = 10;
  for (auto _ : state) {
    Rig rig(sync_ms);
    auto policy = DeploymentPolicy();
    BdmgWearer wearer(policy);
    BdmgController controller(policy);
    TimedBackend timed(*rig.backend);
    SessionConfig sc;
    sc.duration_s = seconds;
    sc.realtime = true;
    SessionRunner runner(sc, timed, wearer, controller, Gait(), {}, nullptr);
    const BusTime t0 = BusClock::now();
    const SessionOutcome outcome = runner.Run();
    const BusTime t1 = BusClock::now();
    const SessionSnapshot snap = runner.Snapshot();
    if (outcome != SessionOutcome::kCompleted) {
      state.SkipWithError(("session ended " + std::string(SessionOutcomeName(outcome))).c_str());
      return;
    }
    // SYNC on the drives' side during the session
    std::vector<BusTime> syncs;
    for (const BusTime& s : rig.probe.Syncs()) {
      if (s >= t0 && s <= t1) syncs.push_back(s);
    }
    std::vector<double> interval_us, deviation_us;
    for (std::size_t i = 1; i < syncs.size(); ++i) {
      interval_us.push_back(Us(syncs[i] - syncs[i - 1]));
      deviation_us.push_back(std::abs(interval_us.back() - 1000.0 * sync_ms));
    }
    const double sync_hz =
        (syncs.size() - 1) / std::chrono::duration<double>(syncs.back() - syncs.front()).count();
    // tick -> first RPDO carrying that tick's target on the drives' bus
    const std::vector<Probe::Target> frames = rig.probe.Targets();
    std::vector<double> latency_us;
    std::size_t f = 0;
    int32_t previous = INT32_MIN;
    for (const Probe::Target& a : timed.applied_) {
      const bool fresh = a.counts != previous;
      previous = a.counts;
      if (!fresh) continue;
      while (f < frames.size() && frames[f].at < a.at) ++f;
      std::size_t g = f;
      while (g < frames.size() && frames[g].counts != a.counts && frames[g].at - a.at < 200ms) ++g;
      if (g < frames.size() && frames[g].counts == a.counts)
        latency_us.push_back(Us(frames[g].at - a.at));
    }
    const double control_hz = snap.ticks / std::chrono::duration<double>(t1 - t0).count();
    state.counters["sync_hz"] = sync_hz;
    state.counters["sync_interval_p50_us"] = Percentile(interval_us, 50);
    state.counters["sync_interval_p99_us"] = Percentile(interval_us, 99);
    state.counters["sync_jitter_p50_us"] = Percentile(deviation_us, 50);
    state.counters["sync_jitter_p99_us"] = Percentile(deviation_us, 99);
    state.counters["control_hz"] = control_hz;
    state.counters["overruns"] = static_cast<double>(snap.overruns);
    state.counters["tick_to_frame_p50_us"] = Percentile(latency_us, 50);
    state.counters["tick_to_frame_p99_us"] = Percentile(latency_us, 99);
    state.counters["tick_to_frame_jitter_us"] =
        Percentile(latency_us, 99) - Percentile(latency_us, 50);
    state.counters["matched_ticks"] = static_cast<double>(latency_us.size());
    state.counters["audit_anomalies"] = static_cast<double>(rig.backend->AuditStats().Anomalies());
    rig.backend->Shutdown();
  }
}
BENCHMARK(BM_CanCycleWithController)
    ->Arg(2)
    ->Arg(20)
    ->ArgName("sync_ms")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_HeartbeatLossReaction(benchmark::State& state) {
  const int sync_ms = static_cast<int>(state.range(0));
  std::vector<double> detect, seen, hold, quick_stop, total;
  for (auto _ : state) {
    Rig rig(sync_ms);
    ReferenceWearer wearer;
    PositionController controller;
    SessionConfig sc;
    sc.duration_s = 5;
    sc.realtime = true;
    SessionRunner runner(sc, *rig.backend, wearer, controller, Gait(), {}, nullptr);
    runner.Start();
    while (rig.backend->SessionTimeNow() < 1.0) std::this_thread::sleep_for(1ms);
    const double injected = rig.backend->SessionTimeNow();
    rig.drives[3]->InjectFault(DriveFault::kHeartbeatLoss);
    double detected = -1, stopped = -1;
    for (int i = 0; i < 4000 && stopped < 0; ++i) {
      const double now = rig.backend->SessionTimeNow();
      if (detected < 0 &&
          (rig.backend->Master().LatestActuals().AnyFlags() & kDriveHeartbeatLost)) {
        detected = now;
      }
      bool all = true;
      for (const auto& d : rig.drives) all &= d->Status().state == Cia402State::kQuickStopActive;
      if (all) stopped = now;
      std::this_thread::sleep_for(200us);
    }
    runner.Join();
    const CanReactionTimes rt = rig.backend->ReactionTimes();
    if (detected < 0 || stopped < 0 || rt.hold_s < 0) {
      state.SkipWithError("no detection / quick stop");
      return;
    }
    detect.push_back(1000 * (detected - injected));
    seen.push_back(1000 * (rt.condition_seen_s - detected));
    hold.push_back(1000 * (rt.hold_s - rt.condition_seen_s));
    quick_stop.push_back(1000 * (stopped - rt.hold_s));
    total.push_back(1000 * (stopped - detected));
    rig.backend->Shutdown();
  }
  const auto mx = [](const std::vector<double>& v) {
    return *std::max_element(v.begin(), v.end());
  };
  state.counters["detect_ms_max"] = mx(detect);
  state.counters["detect_ms_p50"] = Percentile(detect, 50);
  state.counters["tick_sees_it_ms_max"] = mx(seen);
  state.counters["hold_after_seen_ms_max"] = mx(hold);
  state.counters["quick_stop_after_hold_ms_max"] = mx(quick_stop);
  state.counters["quick_stop_after_detect_ms_max"] = mx(total);
  state.counters["quick_stop_after_detect_ms_p50"] = Percentile(total, 50);
}
BENCHMARK(BM_HeartbeatLossReaction)
    ->Arg(2)
    ->Arg(20)
    ->ArgName("sync_ms")
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace exo::hw

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  QLoggingCategory::setFilterRules("qt.canbus.plugins.virtualcan.info=false");
  exo::hw::g_interface = exo::hw::test::VirtualCanInterface(exo::hw::test::FreeLocalPort());
  exo::hw::CanBusOptions hub_options;
  hub_options.plugin = "virtualcan";
  hub_options.interface = exo::hw::g_interface;
  exo::hw::CanBus hub(hub_options, {});  // hosts the TCP hub for the whole run
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
