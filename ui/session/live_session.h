#pragma once
// What the UI needs of a session that runs: the control loop's snapshots and commands, and the
// model pose for the live view. app/gui implements it (the only place that constructs backends,
// controllers and the recorder, DESIGN.md "Layout"); the UI never constructs one.

#include <mujoco/mujoco.h>

#include <QMetaType>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/geometry/convex_polygon.h"
#include "core/metrics/sample.h"
#include "core/metrics/session_metrics.h"
#include "core/session/session_runner.h"
#include "database/records.h"

namespace exo::ui {

/// What the New session screen asks for.
struct SessionRequest {
  SessionPlan plan;              ///< patient, protocol and parameters, stored as planned
  std::string who = "clinician"; ///< audit actor
  bool realtime = true;          ///< live view: wall-clock ticks; batch trials: as fast as possible
  bool stop_on_fall = true;      ///< end the session when the wearer falls
  double control_dt_s = 0;       ///< simulation control period, s (0: the simulator's 0.02 s)
  std::string can_plugin;        ///< hardware mode: Qt SerialBus plugin
  std::string can_interface;     ///< hardware mode: interface name
};

/// How a session ended and what was stored.
struct SessionResult {
  int64_t session_id = 0;
  SessionOutcome outcome = SessionOutcome::kRunning;
  SessionStatus status = SessionStatus::kRunning;  ///< as stored (completed, fell or aborted)
  double seconds = 0;                              ///< session time reached, s
  uint64_t ticks = 0, overruns = 0, sink_overflows = 0;
  int64_t samples_written = 0, dropped_samples = 0;
  SessionMetrics metrics;
  bool metrics_stored = false;
  /// What could not be stored, as a clinician reads it; "" when everything was stored.
  std::string error;
};

/// A started session. snapshot(), recentSamples(), supportPolygon(), post(), copyQpos() and
/// loopEnded() may be called from any thread while it runs; finish() once, from any thread
/// except the control loop's (it blocks: join, flush the recorder, store the metrics).
class LiveSession {
 public:
  virtual ~LiveSession() = default;
  /// Database id of the session.
  virtual int64_t sessionId() const = 0;
  /// Control period, s.
  virtual double controlPeriod() const = 0;
  /// Planned length, s (gait cycles converted with the reference cycle duration).
  virtual double plannedDuration() const = 0;
  /// Duration of one reference gait cycle, s.
  virtual double gaitCycleDuration() const = 0;
  /// Latest state of the control loop.
  virtual SessionSnapshot snapshot() const = 0;
  /// Up to `max` most recent samples, oldest first; returns the count.
  virtual std::size_t recentSamples(Sample* out, std::size_t max) const = 0;
  /// Support polygon of the latest tick (world x, y, m).
  virtual ConvexPolygon supportPolygon() const = 0;
  /// Pause / resume / stop / emergency stop: applied at the start of the next control tick.
  virtual void post(SessionCommand command) = 0;
  /// The model drawn by the live view (immutable while the session lives); null: nothing to
  /// draw (hardware without a model).
  virtual const mjModel* model() const = 0;
  /// Copies model()->nq generalized positions of the last tick under a short lock.
  virtual void copyQpos(double* out) const = 0;
  /// True when the control thread runs with realtime scheduling (known after its first tick).
  virtual bool realtimeScheduling() const { return false; }
  /// True once the control loop has returned (finish() then does not wait for it).
  virtual bool loopEnded() const = 0;
  /// Waits for the loop, flushes the recording, stores the metrics and the status. Never
  /// throws: what failed is in SessionResult::error (the samples already written stay).
  virtual SessionResult finish() = 0;
};

/// Starts sessions. Thread-safe: the live view starts from the UI thread, batches of trials
/// from a worker.
class SessionLauncher {
 public:
  virtual ~SessionLauncher() = default;
  /// The model the live view draws, loaded once and immutable while the launcher lives, so the
  /// renderer is ready before a session starts; null: the view uses each session's model.
  virtual const mjModel* viewModel() const { return nullptr; }
  /// Controller names, as stored in SessionParams::controller.
  virtual std::vector<std::string> controllerNames() const = 0;
  /// "" when sessions can run on the exoskeleton; else why not, as a clinician reads it.
  virtual std::string hardwareUnavailableReason() const = 0;
  /// Plans the session in the database, then starts its control loop. Throws std::exception
  /// with a readable message (invalid parameters, missing controller model, hardware not
  /// available); a session that could not start is stored as aborted or not at all.
  virtual std::unique_ptr<LiveSession> start(const SessionRequest& request) = 0;
};

}  // namespace exo::ui

Q_DECLARE_METATYPE(exo::ui::SessionResult)
