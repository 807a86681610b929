#include "database/session_import.h"

#include <string>

#include "database/audit_log.h"
#include "database/metric_repository.h"
#include "database/sample_repository.h"
#include "database/validation.h"

namespace exo {
namespace {

bool Exists(const Database& db, const char* table, int64_t id) {
  Statement query = db.Prepare(std::string("SELECT 1 FROM ") + table + " WHERE id = ?");
  query.BindAll(id);
  return query.Step();
}

// empty text is stored as NULL, as the repositories leave unset timestamps
std::optional<std::string> Timestamp(const std::string& t) {
  return t.empty() ? std::nullopt : std::optional<std::string>(t);
}

}  // namespace

int64_t StoreSessionCopy(const Database& db, const SessionCopy& copy, std::string_view who,
                         std::string_view change) {
  ValidateActor(who);
  const SessionRecord& s = copy.record;
  ValidateSessionParams(s.params);
  if (s.status == SessionStatus::kPlanned || s.status == SessionStatus::kRunning) {
    throw ValidationError("status", "session status '" + std::string(SessionStatusName(s.status)) +
                                        "': only a session that has ended can be imported");
  }
  if (s.planned_at.empty()) throw ValidationError("planned_at", "session planned_at is empty");
  Transaction tx(db);
  if (s.patient_id && !Exists(db, "patients", *s.patient_id)) {
    throw ValidationError("patient_id", "session patient_id = " + std::to_string(*s.patient_id) +
                                            " is not a registered patient");
  }
  if (s.protocol_id && !Exists(db, "protocols", *s.protocol_id)) {
    throw ValidationError("protocol_id", "session protocol_id = " +
                                             std::to_string(*s.protocol_id) +
                                             " is not a stored protocol");
  }
  db.Prepare(
        "INSERT INTO sessions (patient_id, protocol_id, status, planned_at, started_at, ended_at, "
        "run_by, notes, dropped_samples, dropped_events) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")
      .BindAll(s.patient_id, s.protocol_id, SessionStatusName(s.status), s.planned_at,
               Timestamp(s.started_at), Timestamp(s.ended_at), s.run_by, s.notes,
               s.dropped_samples, s.dropped_events)
      .Run();
  const int64_t id = db.LastInsertRowId();
  const SessionParams& p = s.params;
  db.Prepare(
        "INSERT INTO session_params (session_id, controller, mode, duration_s, gait_cycles, "
        "walking_speed_mps, body_weight_support_pct, friction, f_max_hip_n, f_max_knee_n, "
        "f_min_n, safety_threshold_n, seed) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")
      .BindAll(id, p.controller, SessionModeName(p.mode), p.duration_s, p.gait_cycles,
               p.walking_speed_mps, p.body_weight_support_pct, p.friction, p.f_max_hip_n,
               p.f_max_knee_n, p.f_min_n, p.safety_threshold_n, static_cast<int64_t>(p.seed))
      .Run();
  SampleRepository samples(db);
  for (const auto& [tick, sample] : copy.samples) samples.AppendSample(id, tick, sample);
  for (const SessionEvent& e : copy.events) samples.AppendEvent(id, e);
  if (!copy.metrics.empty()) MetricRepository(db).Store(id, copy.metrics);
  AuditLog(db).Append(who, "sessions", id, "insert", change);
  tx.Commit();
  return id;
}

}  // namespace exo
