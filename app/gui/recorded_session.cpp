#include "app/gui/recorded_session.h"

#include "core/metrics/metric_values.h"
#include "database/database.h"
#include "database/metric_repository.h"

namespace exo::gui {
namespace {

const char* endReason(SessionOutcome o) {
  switch (o) {
    case SessionOutcome::kCompleted: return "";
    case SessionOutcome::kStopped: return "stopped by the operator";
    case SessionOutcome::kEmergencyStopped: return "emergency stop";
    case SessionOutcome::kFallen: return "the wearer fell";
    case SessionOutcome::kFault: return "fault (see the session's events)";
    case SessionOutcome::kRunning: return "ended while running";
  }
  return "";
}

}  // namespace

RecordedSession::~RecordedSession() { EndIfRunning(); }

void RecordedSession::EndIfRunning() {
  if (runner_ && !finished_) {
    runner_->Post(SessionCommand::kStop);
    finish();
  }
}

void RecordedSession::Start(const ui::SessionRequest& request, SessionConfig config, BackendParts parts,
                            app::ControllerSet controllers, std::shared_ptr<const ReferenceGait> gait,
                            const std::vector<SessionEvent>& setup_events) {
  parts_ = std::move(parts);
  controllers_ = std::move(controllers);
  const int pose_nq = parts_.view_model ? parts_.view_model->nq : 0;
  tap_ = std::make_unique<StateTap>(*parts_.backend, config.realtime,
                                    parts_.backend->SimulatesTime() ? 0 : pose_nq);
  if (!parts_.backend->SimulatesTime() && !tap_->HasPose()) parts_.view_model = nullptr;
  cycle_s_ = gait->CycleDuration();
  planned_s_ = config.duration_s > 0 ? config.duration_s : config.gait_cycles * cycle_s_;
  const double rate = 1.0 / parts_.backend->ControlPeriod();
  metrics_ = std::make_unique<MetricsAccumulator>(MetricsAccumulator::CapacityFor(planned_s_, rate));
  RecorderOptions options;
  // batch trials outrun the writer: the queue then holds the whole session
  if (!config.realtime) options.sample_capacity = MetricsAccumulator::CapacityFor(planned_s_, rate);
  recorder_ = std::make_unique<SqliteRecorder>(db_file_, id_, request.who, options);  // marks running
  for (const SessionEvent& e : setup_events) recorder_->PushEvent(e);
  runner_ = std::make_unique<SessionRunner>(config, *tap_, *controllers_.wearer, *controllers_.controller,
                                            gait, std::vector<SampleSink*>{recorder_.get()}, metrics_.get());
  runner_->Start();
}

ui::SessionResult RecordedSession::finish() {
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
  try {
    if (parts_.after_loop) parts_.after_loop(*recorder_);
  } catch (const std::exception& e) {
    r.error = std::string("ending the backend: ") + e.what() + ". ";
  }
  r.metrics = metrics_->Finish();
  try {
    const RecorderStats stats = recorder_->Finish(r.status, endReason(r.outcome));
    r.samples_written = stats.samples_written;
    r.dropped_samples = stats.dropped_samples;
  } catch (const std::exception& e) {
    r.error += std::string("The end of the session could not be recorded (") + e.what() +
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

}  // namespace exo::gui
