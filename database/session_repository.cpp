#include "database/session_repository.h"

#include <cstdio>
#include <string>

#include "database/audit_log.h"
#include "database/validation.h"

namespace exo {

namespace {

std::string Describe(const SessionParams& p) {
  char length[48];
  if (p.duration_s) {
    std::snprintf(length, sizeof length, "%.10g s", *p.duration_s);
  } else {
    std::snprintf(length, sizeof length, "%d gait cycles", p.gait_cycles.value_or(0));
  }
  return "controller " + p.controller + ", " + std::string(SessionModeName(p.mode)) + ", " + length;
}

bool Exists(const Database& db, const char* table, int64_t id) {
  Statement query = db.Prepare(std::string("SELECT 1 FROM ") + table + " WHERE id = ?");
  query.BindAll(id);
  return query.Step();
}

}  // namespace

int64_t SessionRepository::CreatePlanned(const SessionPlan& plan, std::string_view who) {
  ValidateActor(who);
  ValidateSessionParams(plan.params);
  Transaction tx(db_);
  if (plan.patient_id && !Exists(db_, "patients", *plan.patient_id)) {
    throw ValidationError("patient_id", "session patient_id = " + std::to_string(*plan.patient_id) +
                                            " is not a registered patient");
  }
  if (plan.protocol_id && !Exists(db_, "protocols", *plan.protocol_id)) {
    throw ValidationError(
        "protocol_id",
        "session protocol_id = " + std::to_string(*plan.protocol_id) + " is not a stored protocol");
  }
  db_.Prepare(
         "INSERT INTO sessions (patient_id, protocol_id, status, planned_at, notes) "
         "VALUES (?, ?, 'planned', ?, ?)")
      .BindAll(plan.patient_id, plan.protocol_id, UtcTimestamp(), plan.notes)
      .Run();
  const int64_t id = db_.LastInsertRowId();
  const SessionParams& p = plan.params;
  db_.Prepare(
         "INSERT INTO session_params (session_id, controller, mode, duration_s, gait_cycles, "
         "walking_speed_mps, body_weight_support_pct, friction, f_max_hip_n, f_max_knee_n, "
         "f_min_n, safety_threshold_n, seed) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")
      .BindAll(id, p.controller, SessionModeName(p.mode), p.duration_s, p.gait_cycles,
               p.walking_speed_mps, p.body_weight_support_pct, p.friction, p.f_max_hip_n,
               p.f_max_knee_n, p.f_min_n, p.safety_threshold_n, static_cast<int64_t>(p.seed))
      .Run();
  std::string change = "planned session: " + Describe(p);
  if (plan.patient_id) {
    change += ", patient id " + std::to_string(*plan.patient_id);
  }
  if (plan.protocol_id) {
    change += ", protocol id " + std::to_string(*plan.protocol_id);
  }
  AuditLog(db_).Append(who, "sessions", id, "insert", change);
  tx.Commit();
  return id;
}

SessionRunLock SessionRepository::MarkRunning(int64_t id, std::string_view who) {
  ValidateActor(who);
  // lock before the status says 'running', so a concurrent open never sees it running unlocked
  SessionRunLock lock(db_.file_name(), id);
  Transaction tx(db_);
  const SessionRecord session = Get(id);
  if (session.status != SessionStatus::kPlanned) {
    throw DatabaseError("session " + std::to_string(id) + " is " +
                        std::string(SessionStatusName(session.status)) +
                        "; only a planned session can start running");
  }
  db_.Prepare("UPDATE sessions SET status = 'running', started_at = ?, run_by = ? WHERE id = ?")
      .BindAll(UtcTimestamp(), who, id)
      .Run();
  AuditLog(db_).Append(who, "sessions", id, "update", "status planned -> running");
  tx.Commit();
  return lock;
}

void SessionRepository::MarkCompleted(int64_t id, std::string_view who) {
  Finish(id, SessionStatus::kCompleted, who, {});
}

void SessionRepository::MarkAborted(int64_t id, std::string_view who, std::string_view reason) {
  Finish(id, SessionStatus::kAborted, who, reason);
}

void SessionRepository::MarkInterrupted(int64_t id, std::string_view who, std::string_view reason) {
  Finish(id, SessionStatus::kInterrupted, who, reason);
}

void SessionRepository::Finish(int64_t id, SessionStatus status, std::string_view who,
                               std::string_view reason, int64_t dropped_samples,
                               int64_t dropped_events) {
  ValidateActor(who);
  Transaction tx(db_);
  const SessionRecord session = Get(id);
  const bool allowed =
      (session.status == SessionStatus::kRunning &&
       (status == SessionStatus::kCompleted || status == SessionStatus::kFell ||
        status == SessionStatus::kAborted || status == SessionStatus::kInterrupted)) ||
      (session.status == SessionStatus::kPlanned && status == SessionStatus::kAborted);
  if (!allowed) {
    throw DatabaseError("session " + std::to_string(id) + " is " +
                        std::string(SessionStatusName(session.status)) + "; it cannot become " +
                        std::string(SessionStatusName(status)));
  }
  std::optional<std::string> ended;
  if (status != SessionStatus::kInterrupted) {
    ended = UtcTimestamp();
  }
  db_.Prepare(
         "UPDATE sessions SET status = ?, ended_at = ?, dropped_samples = ?, dropped_events = ? "
         "WHERE id = ?")
      .BindAll(SessionStatusName(status), ended, dropped_samples, dropped_events, id)
      .Run();
  std::string change = "status " + std::string(SessionStatusName(session.status)) + " -> " +
                       std::string(SessionStatusName(status));
  if (!reason.empty()) {
    change += ": " + std::string(reason);
  }
  if (dropped_samples != 0 || dropped_events != 0) {
    change += "; recorder dropped " + std::to_string(dropped_samples) + " samples, " +
              std::to_string(dropped_events) + " events";
  }
  AuditLog(db_).Append(who, "sessions", id, "update", change);
  tx.Commit();
}

void SessionRepository::UpdateNotes(int64_t id, std::string_view notes, std::string_view who) {
  ValidateActor(who);
  Transaction tx(db_);
  const SessionRecord session = Get(id);
  if (session.notes == notes) {
    return;
  }
  db_.Prepare("UPDATE sessions SET notes = ? WHERE id = ?").BindAll(notes, id).Run();
  AuditLog(db_).Append(who, "sessions", id, "update", "notes changed");
  tx.Commit();
}

std::vector<SessionRecord> SessionRepository::Query(std::string_view where,
                                                    std::optional<int64_t> key) const {
  Statement query = db_.Prepare(
      "SELECT s.id, s.patient_id, s.protocol_id, s.status, s.planned_at, s.started_at, "
      "s.ended_at, s.run_by, s.notes, s.dropped_samples, s.dropped_events, p.controller, p.mode, "
      "p.duration_s, p.gait_cycles, p.walking_speed_mps, p.body_weight_support_pct, p.friction, "
      "p.f_max_hip_n, p.f_max_knee_n, p.f_min_n, p.safety_threshold_n, p.seed "
      "FROM sessions s JOIN session_params p ON p.session_id = s.id " +
      std::string(where) + " ORDER BY s.id");
  if (key) {
    query.Bind(1, *key);
  }
  std::vector<SessionRecord> sessions;
  while (query.Step()) {
    SessionRecord r;
    r.id = query.Int64(0);
    r.patient_id = query.OptionalInt64(1);
    r.protocol_id = query.OptionalInt64(2);
    r.status = ParseSessionStatus(query.Text(3));
    r.planned_at = query.Text(4);
    r.started_at = query.Text(5);
    r.ended_at = query.Text(6);
    r.run_by = query.Text(7);
    r.notes = query.Text(8);
    r.dropped_samples = query.Int64(9);
    r.dropped_events = query.Int64(10);
    SessionParams& p = r.params;
    p.controller = query.Text(11);
    p.mode = ParseSessionMode(query.Text(12));
    p.duration_s = query.OptionalDouble(13);
    if (const auto cycles = query.OptionalInt64(14)) {
      p.gait_cycles = static_cast<int>(*cycles);
    }
    p.walking_speed_mps = query.Double(15);
    p.body_weight_support_pct = query.Double(16);
    p.friction = query.Double(17);
    p.f_max_hip_n = query.Double(18);
    p.f_max_knee_n = query.Double(19);
    p.f_min_n = query.Double(20);
    p.safety_threshold_n = query.Double(21);
    p.seed = static_cast<uint64_t>(query.Int64(22));
    sessions.push_back(std::move(r));
  }
  return sessions;
}

std::optional<SessionRecord> SessionRepository::Find(int64_t id) const {
  std::vector<SessionRecord> found = Query("WHERE s.id = ?", id);
  if (found.empty()) {
    return std::nullopt;
  }
  return found.front();
}

SessionRecord SessionRepository::Get(int64_t id) const {
  std::optional<SessionRecord> session = Find(id);
  if (!session) {
    throw DatabaseError("database " + db_.path() + ": no session with id " + std::to_string(id));
  }
  return *session;
}

std::vector<SessionRecord> SessionRepository::ListByPatient(int64_t patient_id) const {
  return Query("WHERE s.patient_id = ?", patient_id);
}

std::vector<SessionRecord> SessionRepository::ListAll() const { return Query("", std::nullopt); }

}  // namespace exo
