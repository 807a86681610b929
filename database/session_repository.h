#pragma once
// Sessions: planning with their parameters, and the status lifecycle
// planned -> running -> completed | fell | aborted | interrupted (planned -> aborted = cancelled).

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "database/database.h"
#include "database/records.h"
#include "database/session_run_lock.h"

namespace exo {

/// Reads and writes sessions. Every change is audited in its transaction; a transition the
/// lifecycle does not allow throws DatabaseError and changes nothing. Same thread rules as the
/// Database.
class SessionRepository {
 public:
  /// Works on `db`, which must outlive this object.
  explicit SessionRepository(const Database& db) : db_(db) {}

  /// Stores a 'planned' session with a snapshot of its parameters; returns its id. Throws
  /// ValidationError (parameters, unknown patient or protocol) and DatabaseError.
  int64_t CreatePlanned(const SessionPlan& plan, std::string_view who);

  /// planned -> running: sets started_at and run_by = who. The returned lock marks the session
  /// as live (session_run_lock.h): keep it for as long as the session runs; once it is released
  /// while the status is still 'running', the next Database open marks the session
  /// 'interrupted'. SqliteRecorder calls this itself. Throws DatabaseError.
  [[nodiscard]] SessionRunLock MarkRunning(int64_t id, std::string_view who);
  /// running -> completed. Throws DatabaseError.
  void MarkCompleted(int64_t id, std::string_view who);
  /// planned | running -> aborted; `reason` goes into the audit row. Throws DatabaseError.
  void MarkAborted(int64_t id, std::string_view who, std::string_view reason = {});
  /// running -> interrupted; `reason` goes into the audit row. Throws DatabaseError.
  void MarkInterrupted(int64_t id, std::string_view who, std::string_view reason = {});
  /// Ends a session with `status` (completed, fell, aborted or interrupted), sets ended_at (not for
  /// interrupted) and stores the recorder's dropped counts. Throws DatabaseError.
  void Finish(int64_t id, SessionStatus status, std::string_view who, std::string_view reason,
              int64_t dropped_samples = 0, int64_t dropped_events = 0);
  /// Replaces the session's notes. Throws DatabaseError.
  void UpdateNotes(int64_t id, std::string_view notes, std::string_view who);

  /// The session with `id` and its parameters, if any.
  std::optional<SessionRecord> Find(int64_t id) const;
  /// Throws DatabaseError when there is no session `id`.
  SessionRecord Get(int64_t id) const;
  /// Sessions of one patient, oldest first.
  std::vector<SessionRecord> ListByPatient(int64_t patient_id) const;
  /// All sessions, oldest first.
  std::vector<SessionRecord> ListAll() const;

 private:
  std::vector<SessionRecord> Query(std::string_view where, std::optional<int64_t> key) const;

  const Database& db_;
};

}  // namespace exo
