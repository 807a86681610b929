#include "app/gui/simulation_launcher.h"

#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <mutex>
#include <stdexcept>

#include "app/wiring/controllers.h"
#include "core/metrics/metric_values.h"
#include "core/metrics/metrics_accumulator.h"
#include "core/sim/exo_simulation.h"
#include "core/sim/protocol.h"
#include "core/sim/sim_backend.h"
#include "database/database.h"
#include "database/metric_repository.h"
#include "database/protocol_repository.h"
#include "database/session_repository.h"
#include "database/sqlite_recorder.h"

namespace exo::gui {
namespace {

// Passes every call to the simulation and keeps a copy of the support polygon of the latest
// tick for the live view (a fixed-size value copied under a short lock: no allocation). In a
// realtime session it asks, on the control thread's first tick, for realtime scheduling
// (SCHED_FIFO): the loop then keeps its deadlines while the renderer, the UI and other programs
// share the cores. Without the privilege the loop runs at normal priority.
class SupportTap final : public Backend {
 public:
  SupportTap(Backend& inner, bool realtime) : inner_(inner), want_realtime_(realtime) {}
  bool RealtimeScheduling() const { return realtime_.load(std::memory_order_relaxed); }
  std::string_view Name() const override { return inner_.Name(); }
  double ControlPeriod() const override { return inner_.ControlPeriod(); }
  bool SimulatesTime() const override { return inner_.SimulatesTime(); }
  BackendStatus Read(RobotState* state) noexcept override {
    if (want_realtime_) {
      want_realtime_ = false;
      sched_param param{};
      param.sched_priority = kControlPriority;
      realtime_.store(pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0,
                      std::memory_order_relaxed);
    }
    const BackendStatus s = inner_.Read(state);
    std::lock_guard lock(mutex_);
    polygon_ = state->support;
    return s;
  }
  BackendStatus Apply(const JointTargets& targets) noexcept override { return inner_.Apply(targets); }
  void Hold() noexcept override { inner_.Hold(); }
  BackendHealth Health() const noexcept override { return inner_.Health(); }
  std::size_t TakeEvents(SessionEvent* out, std::size_t max) noexcept override {
    return inner_.TakeEvents(out, max);
  }
  ConvexPolygon Polygon() const {
    std::lock_guard lock(mutex_);
    return polygon_;
  }

 private:
  // below the kernel's own realtime threads (50), above everything at normal priority
  static constexpr int kControlPriority = 20;
  Backend& inner_;
  bool want_realtime_;  // control thread only
  std::atomic<bool> realtime_{false};
  mutable std::mutex mutex_;
  ConvexPolygon polygon_;
};

const char* endReason(SessionOutcome o) {
  switch (o) {
    case SessionOutcome::kCompleted: return "";
    case SessionOutcome::kStopped: return "stopped by the operator";
    case SessionOutcome::kEmergencyStopped: return "emergency stop";
    case SessionOutcome::kFallen: return "the wearer fell";
    case SessionOutcome::kFault: return "backend fault";
    case SessionOutcome::kRunning: return "ended while running";
  }
  return "";
}

class SimulatedSession final : public ui::LiveSession {
 public:
  SimulatedSession(const std::string& db_file, int64_t id, const ui::SessionRequest& request,
                   const Protocol* protocol, std::shared_ptr<const ReferenceGait> gait)
      : db_file_(db_file), id_(id) {
    const SessionParams& p = request.plan.params;
    controllers_ = app::MakeControllers(p.controller, std::nullopt);
    SimConfig sim;
    sim.friction = p.friction;
    sim.body_weight_support = p.body_weight_support_pct / 100.0;
    sim.force.f_max_hip = p.f_max_hip_n;
    sim.force.f_max_knee = p.f_max_knee_n;
    sim.force.f_min = p.f_min_n;
    if (request.control_dt_s > 0) sim.control_dt = request.control_dt_s;
    sim.Validate();
    auto simulation = std::make_unique<ExoSimulation>(sim, gait);
    if (protocol) simulation->SetProtocol(*protocol, p.seed);
    SessionConfig config;
    config.duration_s = p.duration_s.value_or(0);
    config.gait_cycles = p.gait_cycles.value_or(0);
    config.realtime = request.realtime;
    config.stop_on_fall = request.stop_on_fall;
    config.recent_samples = 1024;
    config.safety.force_threshold_n = p.safety_threshold_n;
    config.Validate();
    backend_ = std::make_unique<SimBackend>(std::move(simulation), config.start_phase);
    tap_ = std::make_unique<SupportTap>(*backend_, request.realtime);
    cycle_s_ = gait->CycleDuration();
    planned_s_ = config.duration_s > 0 ? config.duration_s : config.gait_cycles * cycle_s_;
    const double rate = 1.0 / backend_->ControlPeriod();
    metrics_ = std::make_unique<MetricsAccumulator>(MetricsAccumulator::CapacityFor(planned_s_, rate));
    RecorderOptions options;
    // batch trials outrun the writer: the queue then holds the whole session
    if (!request.realtime) options.sample_capacity = MetricsAccumulator::CapacityFor(planned_s_, rate);
    recorder_ = std::make_unique<SqliteRecorder>(db_file, id, request.who, options);  // marks running
    runner_ = std::make_unique<SessionRunner>(config, *tap_, *controllers_.wearer, *controllers_.controller,
                                              gait, std::vector<SampleSink*>{recorder_.get()}, metrics_.get());
    runner_->Start();
  }

  ~SimulatedSession() override {
    if (!finished_) {
      runner_->Post(SessionCommand::kStop);
      finish();
    }
  }

  int64_t sessionId() const override { return id_; }
  double controlPeriod() const override { return backend_->ControlPeriod(); }
  double plannedDuration() const override { return planned_s_; }
  double gaitCycleDuration() const override { return cycle_s_; }
  SessionSnapshot snapshot() const override { return runner_->Snapshot(); }
  std::size_t recentSamples(Sample* out, std::size_t max) const override {
    return runner_->RecentSamples(out, max);
  }
  ConvexPolygon supportPolygon() const override { return tap_->Polygon(); }
  void post(SessionCommand command) override { runner_->Post(command); }
  const mjModel* model() const override { return backend_->Model(); }
  void copyQpos(double* out) const override { backend_->CopyQpos(out); }
  bool realtimeScheduling() const override { return tap_->RealtimeScheduling(); }
  bool loopEnded() const override { return runner_->Snapshot().outcome != SessionOutcome::kRunning; }

  ui::SessionResult finish() override {
    std::lock_guard lock(finish_mutex_);
    if (finished_) return result_;
    ui::SessionResult& r = result_;
    r.session_id = id_;
    r.outcome = runner_->Join();
    const SessionSnapshot snap = runner_->Snapshot();
    r.seconds = snap.sample.time_s;
    r.ticks = snap.ticks;
    r.overruns = snap.overruns;
    r.sink_overflows = snap.sink_overflows;
    r.status = r.outcome == SessionOutcome::kCompleted ? SessionStatus::kCompleted : SessionStatus::kAborted;
    r.metrics = metrics_->Finish();
    try {
      const RecorderStats stats = recorder_->Finish(r.status, endReason(r.outcome));
      r.samples_written = stats.samples_written;
      r.dropped_samples = stats.dropped_samples;
    } catch (const std::exception& e) {
      r.error = std::string("the end of the session could not be recorded (") + e.what() +
                "); the samples written so far are kept and the session will show as interrupted. ";
    }
    try {
      Database db(db_file_);
      MetricRepository(db).Store(id_, ToMetricValues(r.metrics));
      r.metrics_stored = true;
    } catch (const std::exception& e) {
      r.error += std::string("The session's metrics could not be stored (") + e.what() +
                 "); the trial report recomputes them from the samples.";
    }
    finished_ = true;
    return r;
  }

 private:
  std::string db_file_;
  int64_t id_;
  app::ControllerSet controllers_;
  std::unique_ptr<SimBackend> backend_;
  std::unique_ptr<SupportTap> tap_;
  std::unique_ptr<MetricsAccumulator> metrics_;
  std::unique_ptr<SqliteRecorder> recorder_;
  std::unique_ptr<SessionRunner> runner_;
  double planned_s_ = 0, cycle_s_ = 1;
  std::mutex finish_mutex_;
  bool finished_ = false;
  ui::SessionResult result_;
};

}  // namespace

SimulationLauncher::SimulationLauncher(std::string db_file, std::shared_ptr<const ReferenceGait> gait)
    : db_file_(std::move(db_file)), gait_(std::move(gait)), view_model_(LoadModel(DefaultModelPath())) {}

std::vector<std::string> SimulationLauncher::controllerNames() const { return app::ControllerNames(); }

std::string SimulationLauncher::hardwareUnavailableReason() const {
  return "The exoskeleton (CAN bus) backend is not available in this build of ExoBalance: "
         "sessions run in simulation only. Choose Simulation, or install a build with the "
         "hardware backend.";
}

std::unique_ptr<ui::LiveSession> SimulationLauncher::start(const ui::SessionRequest& request) {
  const SessionParams& p = request.plan.params;
  if (p.mode == SessionMode::kHardware) throw std::runtime_error(hardwareUnavailableReason());
  // everything that can refuse the request runs before the session is planned
  app::MakeControllers(p.controller, std::nullopt);
  Database db(db_file_);
  std::optional<Protocol> protocol;
  if (request.plan.protocol_id) {
    const ProtocolRecord record = ProtocolRepository(db).Get(*request.plan.protocol_id);
    protocol = Protocol::FromJson(record.json, "protocol '" + record.name + "'");
  }
  SessionRepository sessions(db);
  const int64_t id = sessions.CreatePlanned(request.plan, request.who);
  try {
    return std::make_unique<SimulatedSession>(db_file_, id, request, protocol ? &*protocol : nullptr, gait_);
  } catch (const std::exception& e) {
    try {
      if (sessions.Get(id).status == SessionStatus::kPlanned) {
        sessions.MarkAborted(id, request.who, std::string("could not start: ") + e.what());
      }
    } catch (const std::exception&) {
      // the planned session stays planned; the message below says why it did not start
    }
    throw;
  }
}

}  // namespace exo::gui
