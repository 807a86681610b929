#pragma once
// One session service for every front end (issue 20 §2): the CLI's `session run` and the GUI's
// launcher both call it, so a session is planned, recorded, run, stored and finished the same
// way wherever it starts (DESIGN.md "A session, as data"):
//
//   plan (SessionRepository::CreatePlanned) -> record (SqliteRecorder: running, run lock)
//   -> run (SessionRunner on its own thread) -> store metrics -> finish (status from outcome).
//
// It also holds the two rules the front ends used to write each their own way: how a session's
// parameters enter the simulation and the safety supervisor (SimConfigFor, SafetyLimitsFor), and
// how a run's outcome becomes the stored status (StatusForOutcome).

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/wiring/controllers.h"
#include "core/control/safety_supervisor.h"
#include "core/geometry/convex_polygon.h"
#include "core/metrics/metric_value.h"
#include "core/metrics/session_metrics.h"
#include "core/session/session_runner.h"
#include "core/sim/exo_simulation.h"
#include "database/records.h"

namespace exo::app {

/// Code of the kInfo event every session records at t = 0 with the run's settings that the
/// session parameters do not hold (backend, wearer, start phase, realtime or batch); its value is
/// the start phase of the reference in [0, 1).
inline constexpr int32_t kRunSettingsEventCode = 0x5E55;

/// The simulation a session's parameters ask for: friction, body-weight support (share of m g),
/// f_max at hip and knee and f_min (N); `control_dt_s` > 0 overrides the control period (s).
SimConfig SimConfigFor(const SessionParams& params, double control_dt_s = 0);

/// The safety supervisor's limits for a session: it warns above the session's safety threshold
/// and holds above the hip's f_max plus the default's sensor-noise margin (N).
SafetyLimits SafetyLimitsFor(const SessionParams& params);

/// The rule from how a run ended to the status stored: it ran to its end -> completed; the wearer
/// fell (the loop ended on a fall, or a fall was counted when the loop did not stop on falls) ->
/// fell; anything else (operator stop, emergency stop, fault) -> aborted. A session that fell is
/// never completed.
SessionStatus StatusForOutcome(SessionOutcome outcome, int falls);

/// What a front end asks for besides the plan.
struct SessionStart {
  SessionPlan plan;                 ///< patient, protocol and parameters, stored as planned
  std::string who = "clinician";    ///< audit actor
  double start_phase = 0;           ///< reference phase at t = 0, [0, 1)
  bool realtime = false;            ///< wall-clock ticks; else batch (always realtime on hardware)
  bool stop_on_fall = true;         ///< end the session when the wearer falls
  double control_dt_s = 0;          ///< simulation control period, s (0: the simulator's)
  std::optional<std::string> model_path;  ///< BDMG model override (CLI --model)
  WearerChoice wearer = WearerChoice::kAuto;
  std::optional<std::string> frames_dir;  ///< simulation in batch mode: PNG frames here
  int frame_every = 5;                    ///< one frame every N control ticks
  // SessionMode::kHardware
  std::string hw_config;      ///< exobalance-hw/1 file
  std::string can_plugin;     ///< QCanBus plugin (empty: the file's)
  std::string can_interface;  ///< interface (empty: the file's)
};

/// How a stored session ended and what was stored.
struct StoredSessionResult {
  int64_t session_id = 0;
  SessionOutcome outcome = SessionOutcome::kRunning;
  SessionStatus status = SessionStatus::kRunning;  ///< as stored (see StatusForOutcome)
  double seconds = 0;                              ///< session time reached, s
  double wall_seconds = 0;                         ///< wall-clock time of the loop, s
  uint64_t ticks = 0, overruns = 0, sink_overflows = 0;
  int64_t samples_written = 0, events_written = 0, dropped_samples = 0, dropped_events = 0;
  SessionMetrics metrics;
  std::vector<MetricValue> metric_values;  ///< as stored (ToMetricValues)
  bool metrics_stored = false;
  std::vector<std::string> frames;  ///< PNG paths written
  /// Hardware: one line on the bus and the drives (rates, frame counts, released or not).
  std::string backend_summary;
  /// What could not be stored or shut down, as a clinician reads it; "" when all went well.
  std::string error;
};

/// Start + Finish on the calling thread (the CLI; the only way to render frames, which the
/// renderer's thread rule ties to the thread that made it). Throws as ServiceSession::Start.
StoredSessionResult RunStoredSession(const std::string& db_file,
                                     std::shared_ptr<const ReferenceGait> gait,
                                     const SessionStart& start);

/// One session of the service, from its plan to its stored end. Start() plans it and starts the
/// loop on its own thread; Finish() waits for the loop and stores the end. The accessors and
/// Post() may be called from any thread while it runs; Finish() from any thread but the loop's.
class ServiceSession {
 public:
  /// Plans `start.plan` in `db_file`, builds the controllers and the backend (MuJoCo, or the
  /// drives over CAN for SessionMode::kHardware), records (the session becomes running) and
  /// starts the loop. Everything that can refuse the request (unknown controller, missing model,
  /// invalid parameters, unknown patient or protocol) throws before anything is written; a
  /// backend that cannot start leaves the session aborted with the reason. `view_model`: drawn
  /// for hardware sessions from the measured state (may be null).
  static std::unique_ptr<ServiceSession> Start(const std::string& db_file,
                                               std::shared_ptr<const ReferenceGait> gait,
                                               const SessionStart& start,
                                               const mjModel* view_model = nullptr);
  /// Stops the loop and stores the end if Finish() was not called.
  ~ServiceSession();
  ServiceSession(const ServiceSession&) = delete;
  ServiceSession& operator=(const ServiceSession&) = delete;

  int64_t SessionId() const;
  /// The wearer model's name ("bdmg", "reference").
  const std::string& WearerName() const;
  double ControlPeriod() const;
  /// Planned length, s (gait cycles converted with the reference cycle duration).
  double PlannedDuration() const;
  double GaitCycleDuration() const;
  SessionSnapshot Snapshot() const;
  std::size_t RecentSamples(Sample* out, std::size_t max) const;
  ConvexPolygon SupportPolygon() const;
  void Post(SessionCommand command);
  /// The model drawn in the live view (null: nothing to draw).
  const mjModel* ViewModel() const;
  /// Copies ViewModel()->nq positions of the latest tick.
  void CopyQpos(double* out) const;
  bool RealtimeScheduling() const;
  bool LoopEnded() const;
  /// Waits for the loop, shuts the backend down, stores the metrics, then the status. Never
  /// throws; a second call returns the first result.
  StoredSessionResult Finish();

  struct Parts;  // the backend-specific parts (session_service.cpp)

 private:
  friend StoredSessionResult RunStoredSession(const std::string&,
                                              std::shared_ptr<const ReferenceGait>,
                                              const SessionStart&);
  explicit ServiceSession(std::unique_ptr<Parts> parts);
  std::unique_ptr<Parts> parts_;
};

}  // namespace exo::app
