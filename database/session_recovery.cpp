#include "database/session_recovery.h"

#include <cstdio>
#include <string>

#include "database/audit_log.h"
#include "database/database.h"
#include "database/session_run_lock.h"

namespace exo {

namespace {

std::vector<int64_t> RunningSessions(const Database& db) {
  Statement query = db.Prepare("SELECT id FROM sessions WHERE status = 'running' ORDER BY id");
  std::vector<int64_t> ids;
  while (query.Step()) {
    ids.push_back(query.Int64(0));
  }
  return ids;
}

}  // namespace

std::vector<int64_t> MarkOrphanedSessionsInterrupted(const Database& db, std::string_view who) {
  std::vector<int64_t> interrupted;
  // the usual case, nothing running, needs no write lock
  if (RunningSessions(db).empty()) {
    return interrupted;
  }
  // under the write lock no recorder can finish (or start) between the check and the update
  Transaction tx(db);
  for (int64_t id : RunningSessions(db)) {
    if (SessionRunLock::IsHeld(db.file_name(), id)) {
      continue;  // a live recorder, in this or another process
    }
    db.Prepare("UPDATE sessions SET status = 'interrupted' WHERE id = ? AND status = 'running'")
        .BindAll(id)
        .Run();
    if (db.Changes() == 0) {
      continue;
    }
    Statement kept = db.Prepare("SELECT count(*), max(time_s) FROM samples WHERE session_id = ?");
    kept.BindAll(id);
    kept.Step();
    char text[160];
    std::snprintf(text, sizeof text,
                  "status running -> interrupted: recorder gone, found at open; %lld samples "
                  "kept, last at t = %.3f s",
                  static_cast<long long>(kept.Int64(0)), kept.IsNull(1) ? 0.0 : kept.Double(1));
    AuditLog(db).Append(who, "sessions", id, "update", text);
    interrupted.push_back(id);
  }
  tx.Commit();
  return interrupted;
}

}  // namespace exo
