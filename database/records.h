#pragma once
// Rows of the clinical record (DESIGN.md "A session, as data"): plain value types, SI units.
// Validation rules and ranges are in validation.h.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/metrics/clinical_limits.h"
#include "core/metrics/metric_value.h"  // MetricValue, the row of a session metric

namespace exo {

/// Sex as recorded in the patient file.
enum class Sex { kUnspecified, kFemale, kMale, kOther };
/// Side affected by the patient's condition.
enum class AffectedSide { kNone, kLeft, kRight, kBoth };

/// A registered patient. `id` is 0 until stored.
struct Patient {
  int64_t id = 0;
  std::string code;    ///< clinic's pseudonymous code, unique (case-insensitive)
  std::string name;    ///< full name; may be empty for pseudonymised studies
  int birth_year = 0;  ///< four-digit year
  Sex sex = Sex::kUnspecified;
  double height_m = 0;                   ///< body height, m
  double weight_kg = 0;                  ///< body mass, kg
  std::optional<double> thigh_length_m;  ///< hip to knee joint centre, m; unset if not measured
  std::optional<double> shank_length_m;  ///< knee to ankle joint centre, m; unset if not measured
  std::string diagnosis;
  AffectedSide affected_side = AffectedSide::kNone;
  std::string notes;
  std::string created_at;  ///< ISO-8601 UTC, set by the repository
  std::string updated_at;  ///< ISO-8601 UTC, set by the repository
};

/// One perturbation event of a protocol, as parsed by core/sim (core/sim/protocol.h) from the
/// protocol's JSON and stored row by row in perturbation_events, so protocols can be queried
/// without parsing JSON (DESIGN.md "Perturbation protocols are data"). The JSON text stays the
/// authoritative definition.
struct ProtocolEventRow {
  std::string kind = "push";          ///< "push" | "interaction" (core/sim PerturbationKind)
  std::string trigger_kind = "time";  ///< "time" | "phase" | "joint_angle"
  /// time: session time, s; phase: gait phase [0, 1); joint_angle: threshold angle, rad, in the
  /// JSON's convention (core/sim: clinical flexion).
  double trigger_value = 0;
  /// Upper end when the value is drawn per session from [trigger_value, max] (time triggers);
  /// unset when fixed.
  std::optional<double> trigger_value_max;
  int trigger_cycle = 0;       ///< phase only: gait cycle index, counted from 0
  bool trigger_rising = true;  ///< joint_angle only: crossing direction
  /// joint_angle only: an ExoJoint key ("right_hip") or a model joint name ("right_hip_y");
  /// empty for other triggers.
  std::string trigger_joint;
  /// left_thigh|right_thigh|left_shank|right_shank|pelvis; alternatives separated by '|' when
  /// one is drawn per session ("right_thigh|right_shank").
  std::string segment = "right_thigh";
  double magnitude_n = 0;                     ///< force magnitude (or lower end of a range), N
  std::optional<double> magnitude_max_n;      ///< upper end when drawn per session, N
  std::array<double, 3> direction{0, 0, -1};  ///< unit vector, world frame (x fwd, y left, z up)
  double duration_s = 0.2;                    ///< s; negative = until released

  bool operator==(const ProtocolEventRow&) const = default;
};

/// A stored perturbation protocol: the JSON text owned by core/sim (core/sim/protocol.h, whose
/// parsed form is exo::Protocol), stored verbatim, and its events as rows.
struct ProtocolRecord {
  int64_t id = 0;
  std::string name;  ///< unique (case-insensitive)
  std::string description;
  std::string json;                      ///< the protocol file's text, verbatim
  std::vector<ProtocolEventRow> events;  ///< parsed events; their count is stored as a summary
  std::string created_at;                ///< ISO-8601 UTC, set by the repository
  std::string updated_at;                ///< ISO-8601 UTC, set by the repository
};

/// Where a session runs.
enum class SessionMode { kSimulation, kHardware };

/// Parameters of one session (a snapshot stored with the session; never shared).
/// Exactly one of duration_s and gait_cycles is set.
struct SessionParams {
  std::string controller;  ///< controller name ("optimal", "position", ...)
  SessionMode mode = SessionMode::kSimulation;
  std::optional<double> duration_s;    ///< session length, s
  std::optional<int> gait_cycles;      ///< session length in gait cycles
  double walking_speed_mps = 0.5;      ///< treadmill / target walking speed, m/s
  double body_weight_support_pct = 0;  ///< body-weight support, % of body weight
  double friction = 1.0;               ///< ground friction coefficient (sliding), -
  double f_max_hip_n = kFMaxHipN;     ///< interaction-force limit at the hip, N (§2.2)
  double f_max_knee_n = kFMaxKneeN;   ///< interaction-force limit at the knee, N
  double f_min_n = kFMinN;            ///< force below which r_s = 1, N
  double safety_threshold_n = kForceSafetyThresholdN;  ///< safety supervisor threshold, N
  uint64_t seed = 0;                   ///< random seed of the session
};

/// Lifecycle of a session: planned -> running -> completed | fell | aborted | interrupted;
/// planned -> aborted (cancelled before it ran). 'fell': the session ended because the wearer
/// fell (never 'completed'); the rule from a run's outcome to its status is in
/// app/wiring/session_service.h.
enum class SessionStatus { kPlanned, kRunning, kCompleted, kAborted, kInterrupted, kFell };

/// What is needed to plan a session.
struct SessionPlan {
  std::optional<int64_t> patient_id;   ///< unset for a simulation without a patient
  std::optional<int64_t> protocol_id;  ///< unset for a session without perturbations
  SessionParams params;
  std::string notes;
};

/// A stored session.
struct SessionRecord {
  int64_t id = 0;
  std::optional<int64_t> patient_id;
  std::optional<int64_t> protocol_id;
  SessionStatus status = SessionStatus::kPlanned;
  SessionParams params;
  std::string planned_at;  ///< ISO-8601 UTC
  std::string started_at;  ///< ISO-8601 UTC; empty until running
  std::string ended_at;    ///< ISO-8601 UTC; empty until it ended (and if interrupted)
  std::string run_by;      ///< who started it; empty until running
  std::string notes;
  int64_t dropped_samples = 0;  ///< samples the recorder's queue could not take
  int64_t dropped_events = 0;   ///< events the recorder's queue could not take
};

/// One row of the append-only audit log.
struct AuditEntry {
  int64_t id = 0;
  std::string at_utc;  ///< ISO-8601 UTC, millisecond resolution
  std::string who;
  std::string table_name;  ///< "patients", "protocols", "sessions"
  int64_t row_id = 0;
  std::string action;  ///< "insert" | "update" | "delete" | "export" (a file written)
  std::string change;  ///< short human-readable description of what changed
};

/// Stable database names of the enumerations ("female", "right", "hardware", "running", ...).
std::string_view SexName(Sex sex);
std::string_view AffectedSideName(AffectedSide side);
std::string_view SessionModeName(SessionMode mode);
std::string_view SessionStatusName(SessionStatus status);
/// Inverse of the above; throw DatabaseError for an unknown name (a corrupt or foreign row).
Sex ParseSex(std::string_view name);
AffectedSide ParseAffectedSide(std::string_view name);
SessionMode ParseSessionMode(std::string_view name);
SessionStatus ParseSessionStatus(std::string_view name);

}  // namespace exo
