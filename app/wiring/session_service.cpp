#include "app/wiring/session_service.h"

#include <QCoreApplication>
#include <QLoggingCategory>
#include <chrono>
#include <iomanip>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "app/wiring/frame_writer.h"
#include "app/wiring/state_tap.h"
#include "core/hw/can_backend.h"
#include "core/metrics/metric_values.h"
#include "core/sim/protocol.h"
#include "core/sim/sim_backend.h"
#include "database/database.h"
#include "database/metric_repository.h"
#include "database/protocol_repository.h"
#include "database/session_repository.h"
#include "database/sqlite_recorder.h"

namespace exo::app {
namespace {

using Clock = std::chrono::steady_clock;

SessionConfig SessionConfigFor(const SessionStart& start, bool hardware) {
  const SessionParams& p = start.plan.params;
  SessionConfig config;
  config.duration_s = p.duration_s.value_or(0);
  config.gait_cycles = p.gait_cycles.value_or(0);
  config.start_phase = start.start_phase;
  config.realtime = start.realtime || hardware;  // hardware runs on the wall clock only
  config.stop_on_fall = start.stop_on_fall;
  config.safety = SafetyLimitsFor(p);
  config.Validate();
  return config;
}

const char* EndReason(SessionOutcome o) {
  switch (o) {
    case SessionOutcome::kCompleted: return "ran to its end";
    case SessionOutcome::kStopped: return "stopped by the operator";
    case SessionOutcome::kEmergencyStopped: return "emergency stop";
    case SessionOutcome::kFallen: return "the wearer fell";
    case SessionOutcome::kFault: return "fault (see the session's events)";
    case SessionOutcome::kRunning: return "ended while running";
  }
  return "";
}

void Drain(hw::CanBackend& backend, SampleSink& sink) {
  SessionEvent events[64];
  for (std::size_t n; (n = backend.TakeEvents(events, 64)) > 0;) {
    for (std::size_t i = 0; i < n; ++i) sink.PushEvent(events[i]);
  }
}

// CanBus needs a QCoreApplication (its I/O thread runs a Qt event loop); the CLI has none
std::unique_ptr<QCoreApplication> EnsureQtApplication() {
  if (QCoreApplication::instance() != nullptr) return nullptr;
  static int argc = 1;
  static char name[] = "exobalance";
  static char* argv[] = {name, nullptr};
  QLoggingCategory::setFilterRules("qt.canbus.plugins.virtualcan.info=false");
  return std::make_unique<QCoreApplication>(argc, argv);
}

}  // namespace

SimConfig SimConfigFor(const SessionParams& p, double control_dt_s) {
  SimConfig sim;
  sim.friction = p.friction;
  sim.body_weight_support = p.body_weight_support_pct / 100.0;
  sim.force.f_max_hip = p.f_max_hip_n;
  sim.force.f_max_knee = p.f_max_knee_n;
  sim.force.f_min = p.f_min_n;
  if (control_dt_s > 0) sim.control_dt = control_dt_s;
  return sim;
}

SafetyLimits SafetyLimitsFor(const SessionParams& p) {
  SafetyLimits limits;
  const double noise_margin_n = SafetyLimits{}.force_hold_n - kFMaxHipN;
  limits.force_threshold_n = p.safety_threshold_n;
  limits.force_hold_n = p.f_max_hip_n + noise_margin_n;
  return limits;
}

SessionStatus StatusForOutcome(SessionOutcome outcome, int falls) {
  if (outcome == SessionOutcome::kFallen) return SessionStatus::kFell;
  if (outcome == SessionOutcome::kCompleted) {
    return falls > 0 ? SessionStatus::kFell : SessionStatus::kCompleted;
  }
  return SessionStatus::kAborted;
}

// Destroyed in reverse order: the runner first, then what it uses.
struct ServiceSession::Parts {
  std::string db_file;
  int64_t id = 0;
  std::string who;
  std::string wearer_name;
  bool hardware = false;
  std::unique_ptr<QCoreApplication> qt;
  ControllerSet controllers;
  std::unique_ptr<SimBackend> sim;
  std::unique_ptr<hw::CanBackend> can;
  std::unique_ptr<StateTap> tap;
  const mjModel* view_model = nullptr;
  double planned_s = 0, cycle_s = 1;
  std::unique_ptr<MetricsAccumulator> metrics;
  std::unique_ptr<SqliteRecorder> recorder;
  std::unique_ptr<FrameWriter> frames;
  std::unique_ptr<SessionRunner> runner;
  Clock::time_point t0;
  uint64_t syncs_before = 0;  // hardware: SYNC count when the loop started
  std::mutex finish_mutex;
  bool finished = false;
  StoredSessionResult result;

  // builds everything after the plan is stored; throws what the parts throw
  void Build(const SessionStart& start, const SessionConfig& config, const SimConfig& sim_config,
             std::optional<hw::HwConfig> hw_config, const std::optional<Protocol>& protocol,
             std::shared_ptr<const ReferenceGait> gait, const mjModel* hw_view_model) {
    std::vector<SessionEvent> setup;
    if (hardware) {
      qt = EnsureQtApplication();
      hw::CanBackendOptions o;
      o.plugin = start.can_plugin;
      o.interface = start.can_interface;
      o.control_period_s = start.control_dt_s > 0 ? start.control_dt_s : SimConfig{}.control_dt;
      o.gait = gait;
      o.start_phase = start.start_phase;
      o.interaction_min_force_n = start.plan.params.f_min_n;
      can = std::make_unique<hw::CanBackend>(std::move(*hw_config), o);
      can->Connect();  // boot, configure, enable: before the session clock starts
      setup = can->TakeSetupLog();
      view_model = hw_view_model;
    } else {
      auto simulation = std::make_unique<ExoSimulation>(sim_config, gait);
      if (protocol) simulation->SetProtocol(*protocol, start.plan.params.seed);
      sim = std::make_unique<SimBackend>(std::move(simulation), config.start_phase);
      view_model = sim->Model();
    }
    Backend& backend = hardware ? static_cast<Backend&>(*can) : static_cast<Backend&>(*sim);
    const int pose_nq = hardware && view_model ? view_model->nq : 0;
    tap = std::make_unique<StateTap>(backend, config.realtime, pose_nq);
    if (hardware && !tap->HasPose()) view_model = nullptr;
    cycle_s = gait->CycleDuration();
    planned_s = config.duration_s > 0 ? config.duration_s : config.gait_cycles * cycle_s;
    const std::size_t capacity =
        MetricsAccumulator::CapacityFor(planned_s, 1.0 / backend.ControlPeriod());
    metrics = std::make_unique<MetricsAccumulator>(capacity);
    RecorderOptions options;
    // batch runs outrun the writer: the queue then holds the whole session
    if (!config.realtime) options.sample_capacity = capacity;
    recorder = std::make_unique<SqliteRecorder>(db_file, id, who, options);  // marks running
    std::ostringstream settings;
    settings << std::fixed << std::setprecision(4) << "run settings: backend "
             << (hardware ? "can" : "sim") << ", wearer " << wearer_name << ", start phase "
             << config.start_phase << (config.realtime ? ", realtime" : ", batch");
    recorder->PushEvent(SessionEvent::Make(0, EventType::kInfo, settings.str(),
                                           kRunSettingsEventCode, config.start_phase));
    for (const SessionEvent& e : setup) recorder->PushEvent(e);
    std::vector<SampleSink*> sinks{recorder.get()};
    if (start.frames_dir) {
      frames = std::make_unique<FrameWriter>(sim->Simulation(), *start.frames_dir,
                                             start.frame_every);
      sinks.push_back(frames.get());
    }
    runner = std::make_unique<SessionRunner>(config, *tap, *controllers.wearer,
                                             *controllers.controller, gait, std::move(sinks),
                                             metrics.get());
  }
};

namespace {

std::unique_ptr<ServiceSession::Parts> Prepare(const std::string& db_file,
                                               std::shared_ptr<const ReferenceGait> gait,
                                               const SessionStart& start,
                                               const mjModel* view_model) {
  auto p = std::make_unique<ServiceSession::Parts>();
  p->db_file = db_file;
  p->who = start.who;
  const SessionParams& params = start.plan.params;
  p->hardware = params.mode == SessionMode::kHardware;
  // --- everything that can refuse the request, before anything is written ---
  if (start.frames_dir && (p->hardware || start.realtime)) {
    throw std::invalid_argument("frames are rendered of simulated sessions in batch mode only");
  }
  p->controllers = MakeControllers(params.controller, start.model_path, start.wearer);
  p->wearer_name = std::string(p->controllers.wearer->Name());
  const SessionConfig config = SessionConfigFor(start, p->hardware);
  const SimConfig sim = SimConfigFor(params, start.control_dt_s);
  sim.Validate();
  std::optional<hw::HwConfig> hw_config;
  if (p->hardware) hw_config = hw::LoadHwConfig(start.hw_config);
  Database db(db_file);
  std::optional<Protocol> protocol;
  if (start.plan.protocol_id) {
    if (auto record = ProtocolRepository(db).Find(*start.plan.protocol_id)) {
      protocol = Protocol::FromJson(record->json, "protocol '" + record->name + "'");
    }  // else CreatePlanned refuses the unknown protocol
  }
  // --- plan ---
  SessionRepository sessions(db);
  p->id = sessions.CreatePlanned(start.plan, start.who);
  // --- record, and the parts the loop runs on ---
  try {
    p->Build(start, config, sim, std::move(hw_config), protocol, std::move(gait), view_model);
  } catch (const std::exception& e) {
    p->runner.reset();
    p->frames.reset();
    if (p->recorder) {
      try {
        p->recorder->Finish(SessionStatus::kAborted, std::string("could not start: ") + e.what());
      } catch (const std::exception&) {
        // the next open marks it interrupted
      }
    } else {
      try {
        sessions.MarkAborted(p->id, start.who, std::string("could not start: ") + e.what());
      } catch (const std::exception&) {
        // the planned session stays planned; the exception says why it did not start
      }
    }
    throw;
  }
  if (p->can) p->syncs_before = p->can->Master().LatestActuals().sync_count;
  p->t0 = Clock::now();
  return p;
}

}  // namespace

ServiceSession::ServiceSession(std::unique_ptr<Parts> parts) : parts_(std::move(parts)) {}

std::unique_ptr<ServiceSession> ServiceSession::Start(const std::string& db_file,
                                                      std::shared_ptr<const ReferenceGait> gait,
                                                      const SessionStart& start,
                                                      const mjModel* view_model) {
  if (start.frames_dir) {
    throw std::invalid_argument("frames are rendered on the calling thread: use RunStoredSession");
  }
  std::unique_ptr<ServiceSession> s(
      new ServiceSession(Prepare(db_file, std::move(gait), start, view_model)));
  s->parts_->runner->Start();
  return s;
}

ServiceSession::~ServiceSession() {
  if (parts_ && parts_->runner && !parts_->finished) {
    parts_->runner->Post(SessionCommand::kStop);
    Finish();
  }
}

int64_t ServiceSession::SessionId() const { return parts_->id; }
const std::string& ServiceSession::WearerName() const { return parts_->wearer_name; }
double ServiceSession::ControlPeriod() const { return parts_->tap->ControlPeriod(); }
double ServiceSession::PlannedDuration() const { return parts_->planned_s; }
double ServiceSession::GaitCycleDuration() const { return parts_->cycle_s; }
SessionSnapshot ServiceSession::Snapshot() const { return parts_->runner->Snapshot(); }
std::size_t ServiceSession::RecentSamples(Sample* out, std::size_t max) const {
  return parts_->runner->RecentSamples(out, max);
}
ConvexPolygon ServiceSession::SupportPolygon() const { return parts_->tap->Polygon(); }
void ServiceSession::Post(SessionCommand command) { parts_->runner->Post(command); }
const mjModel* ServiceSession::ViewModel() const { return parts_->view_model; }
void ServiceSession::CopyQpos(double* out) const {
  if (parts_->sim) {
    parts_->sim->CopyQpos(out);
  } else {
    parts_->tap->CopyPose(out);
  }
}
bool ServiceSession::RealtimeScheduling() const { return parts_->tap->RealtimeScheduling(); }
bool ServiceSession::LoopEnded() const {
  return parts_->runner->Snapshot().outcome != SessionOutcome::kRunning;
}

StoredSessionResult ServiceSession::Finish() {
  Parts& p = *parts_;
  std::lock_guard lock(p.finish_mutex);
  if (p.finished) return p.result;
  StoredSessionResult& r = p.result;
  r.session_id = p.id;
  r.outcome = p.runner->Join();
  r.wall_seconds = std::chrono::duration<double>(Clock::now() - p.t0).count();
  const SessionSnapshot snap = p.runner->Snapshot();
  r.seconds = p.sim ? p.sim->Simulation().Time() : snap.sample.time_s + ControlPeriod();
  r.ticks = snap.ticks;
  r.overruns = snap.overruns;
  r.sink_overflows = snap.sink_overflows;
  if (p.can) {
    try {
      const uint64_t syncs = p.can->Master().LatestActuals().sync_count - p.syncs_before;
      Drain(*p.can, *p.recorder);  // what the runner left when it ended
      const bool released = p.can->Shutdown();
      Drain(*p.can, *p.recorder);
      if (!released) {
        r.error += "The drives were not released in time; check them before the patient leaves "
                   "the exoskeleton. ";
      }
      const hw::CanBusStats bus = p.can->BusStats();
      const hw::FrameAuditStats audit = p.can->AuditStats();
      std::ostringstream line;
      line << std::fixed << std::setprecision(1) << "can: " << p.can->Describe() << ", control "
           << snap.ticks / r.wall_seconds << " Hz (" << snap.ticks << " ticks, " << snap.overruns
           << " overruns), SYNC " << syncs / r.wall_seconds << " Hz (period "
           << std::setprecision(0)
           << 1000 * std::chrono::duration<double>(p.can->Config().bus.sync_period).count()
           << " ms); frames rx " << bus.rx_frames << ", tx " << bus.tx_frames << ", tx failed "
           << bus.tx_failed << ", unexpected " << audit.Anomalies() << "; drives "
           << (released ? "released" : "NOT released in time");
      r.backend_summary = line.str();
    } catch (const std::exception& e) {
      r.error += std::string("Ending the backend: ") + e.what() + ". ";
    }
  }
  if (p.frames) {
    if (!p.frames->Error().empty()) r.error += "Writing frames: " + p.frames->Error() + ". ";
    r.frames = p.frames->Frames();
  }
  r.metrics = p.metrics->Finish();
  r.metric_values = ToMetricValues(r.metrics);
  r.status = StatusForOutcome(r.outcome, r.metrics.falls);
  std::ostringstream reason;
  reason << EndReason(r.outcome) << "; outcome " << SessionOutcomeName(r.outcome) << " at "
         << r.seconds << " s";
  try {
    Database db(p.db_file);
    MetricRepository(db).Store(p.id, r.metric_values);
    r.metrics_stored = true;
  } catch (const std::exception& e) {
    reason << "; metrics not stored: " << e.what();
    r.error += std::string("The session's metrics could not be stored (") + e.what() +
               "); the trial report recomputes them from the samples. ";
  }
  try {
    const RecorderStats stats = p.recorder->Finish(r.status, reason.str());
    r.samples_written = stats.samples_written;
    r.events_written = stats.events_written;
    r.dropped_samples = stats.dropped_samples;
    r.dropped_events = stats.dropped_events;
  } catch (const std::exception& e) {
    r.error += std::string("The end of the session could not be recorded (") + e.what() +
               "); the samples written so far are kept and the session will show as "
               "interrupted. ";
  }
  p.finished = true;
  return r;
}

StoredSessionResult RunStoredSession(const std::string& db_file,
                                     std::shared_ptr<const ReferenceGait> gait,
                                     const SessionStart& start) {
  auto parts = Prepare(db_file, std::move(gait), start, nullptr);
  parts->runner->Run();  // on this thread: a frame writer renders where it was made
  ServiceSession session(std::move(parts));
  return session.Finish();
}

}  // namespace exo::app
