#pragma once
// A session the GUI runs: a backend (simulation or exoskeleton) behind a StateTap, the
// controllers, the SQLite recorder (holding the session's run lock), the metrics and the
// SessionRunner on its own thread. The two launch paths differ only in the backend.

#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "app/gui/state_tap.h"
#include "app/wiring/controllers.h"
#include "core/metrics/metrics_accumulator.h"
#include "database/sqlite_recorder.h"
#include "ui/session/live_session.h"

namespace exo::gui {

/// What differs between backends.
struct BackendParts {
  Backend* backend = nullptr;           ///< owned by the derived class, outlives the runner
  const mjModel* view_model = nullptr;  ///< drawn by the live view (null: nothing)
  /// Copies the view model's qpos (simulation: the backend's; hardware: the tap's pose).
  std::function<void(const StateTap&, double*)> copy_pose;
  /// Called after the loop has ended, before the recording is closed (drain, shut down).
  std::function<void(SampleSink&)> after_loop;
};

/// Implements LiveSession over BackendParts. Start() is called by the derived constructor
/// once its backend exists.
class RecordedSession : public ui::LiveSession {
 public:
  ~RecordedSession() override;

  int64_t sessionId() const override { return id_; }
  double controlPeriod() const override { return parts_.backend->ControlPeriod(); }
  double plannedDuration() const override { return planned_s_; }
  double gaitCycleDuration() const override { return cycle_s_; }
  SessionSnapshot snapshot() const override { return runner_->Snapshot(); }
  std::size_t recentSamples(Sample* out, std::size_t max) const override {
    return runner_->RecentSamples(out, max);
  }
  ConvexPolygon supportPolygon() const override { return tap_->Polygon(); }
  void post(SessionCommand command) override { runner_->Post(command); }
  const mjModel* model() const override { return parts_.view_model; }
  void copyQpos(double* out) const override { parts_.copy_pose(*tap_, out); }
  bool realtimeScheduling() const override { return tap_->RealtimeScheduling(); }
  bool loopEnded() const override { return runner_->Snapshot().outcome != SessionOutcome::kRunning; }
  ui::SessionResult finish() override;

 protected:
  RecordedSession(std::string db_file, int64_t id) : db_file_(std::move(db_file)), id_(id) {}
  /// Builds the recorder (marks the session running), the metrics and the runner, and starts
  /// the loop. `config` is complete (length, realtime, safety). Throws what the parts throw.
  void Start(const ui::SessionRequest& request, SessionConfig config, BackendParts parts,
             app::ControllerSet controllers, std::shared_ptr<const ReferenceGait> gait,
             const std::vector<SessionEvent>& setup_events = {});
  /// Stops the loop and stores the session if finish() was not called (derived destructors call
  /// it first, while their backend still exists).
  void EndIfRunning();

 private:
  std::string db_file_;
  int64_t id_;
  BackendParts parts_;
  app::ControllerSet controllers_;
  std::unique_ptr<StateTap> tap_;
  std::unique_ptr<MetricsAccumulator> metrics_;
  std::unique_ptr<SqliteRecorder> recorder_;
  std::unique_ptr<SessionRunner> runner_;
  double planned_s_ = 0, cycle_s_ = 1;
  std::mutex finish_mutex_;
  bool finished_ = false;
  ui::SessionResult result_;
};

}  // namespace exo::gui
