// 'fell' as a session status (issue 20 §2): a schema-2 file (built as an older ExoBalance left
// it) is migrated so that sessions which ended with a fall event — stored 'completed' by the old
// CLI, 'aborted' by the old GUI — read 'fell', each change audited, and nothing else changes: the
// rebuilt sessions table keeps every row, and its samples, events, metrics and parameters stay
// (dropping the old table must not cascade). A recorder and the repository can end a session as
// 'fell'.

#include <sqlite3.h>

#include <QTemporaryDir>
#include <QtTest>
#include <string>

#include "database/audit_log.h"
#include "database/database.h"
#include "database/migrations.h"
#include "database/session_repository.h"
#include "database/sqlite_recorder.h"
#include "tests/database/test_support.h"

using namespace exo;
using exo::test::DbPath;
using exo::test::QueryInt;
using exo::test::QueryText;

namespace {

struct RawDb {
  sqlite3* db = nullptr;
  explicit RawDb(const std::string& path) { sqlite3_open(path.c_str(), &db); }
  ~RawDb() { sqlite3_close(db); }
  int Exec(const std::string& sql) {
    return sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr);
  }
};

// a schema-2 session with one sample, its parameters, one metric and the given events
std::string OldSession(int id, const char* status, bool fall) {
  const std::string s = std::to_string(id);
  std::string sql =
      "INSERT INTO sessions (id, status, planned_at, started_at, ended_at, run_by) VALUES (" + s +
      ", '" + status + "', 'p', 's', 'e', 'old');"
      "INSERT INTO session_params (session_id, controller, mode, duration_s, walking_speed_mps, "
      "body_weight_support_pct, friction, f_max_hip_n, f_max_knee_n, f_min_n, "
      "safety_threshold_n, seed) VALUES (" + s + ", 'position', 'simulation', 3, 1, 0, 1.7, 300, "
      "65, 10, 180, 1);"
      "INSERT INTO samples (session_id, tick, time_s, support_points, force_leg, flags) VALUES (" +
      s + ", 0, 0, 4, -1, 0);"
      "INSERT INTO metrics (session_id, name, value, unit) VALUES (" + s +
      ", 'distance', 1.5, 'm');"
      "INSERT INTO events (session_id, time_s, type, code, message) VALUES (" + s +
      ", 0, 'info', 0, 'run settings');";
  if (fall) {
    sql += "INSERT INTO events (session_id, time_s, type, code, message) VALUES (" + s +
           ", 1.5, 'fall', 0, 'fall detected');";
  }
  return sql;
}

}  // namespace

class SessionStatusMigrationTest : public QObject {
  Q_OBJECT

 private slots:
  void fallenSessionsOfSchema2BecomeFell() {
    QTemporaryDir dir;
    const std::string path = DbPath(dir);
    {
      RawDb raw(path);
      QCOMPARE(raw.Exec(std::string(Migrations()[0].sql)), SQLITE_OK);
      QCOMPARE(raw.Exec(std::string(Migrations()[1].sql)), SQLITE_OK);
      QCOMPARE(raw.Exec("PRAGMA application_id = " + std::to_string(Database::kApplicationId) +
                        "; PRAGMA user_version = 2"),
               SQLITE_OK);
      QCOMPARE(raw.Exec(OldSession(1, "completed", true)), SQLITE_OK);   // old CLI
      QCOMPARE(raw.Exec(OldSession(2, "aborted", true)), SQLITE_OK);     // old GUI
      QCOMPARE(raw.Exec(OldSession(3, "completed", false)), SQLITE_OK);  // walked to the end
      QCOMPARE(raw.Exec(OldSession(4, "aborted", false)), SQLITE_OK);    // stopped
    }
    Database db(path);
    QCOMPARE(db.schema_version(), LatestSchemaVersion());
    SessionRepository sessions(db);
    QCOMPARE(sessions.Get(1).status, SessionStatus::kFell);
    QCOMPARE(sessions.Get(2).status, SessionStatus::kFell);
    QCOMPARE(sessions.Get(3).status, SessionStatus::kCompleted);
    QCOMPARE(sessions.Get(4).status, SessionStatus::kAborted);
    QCOMPARE(sessions.Get(1).ended_at, std::string("e"));
    QCOMPARE(sessions.Get(2).run_by, std::string("old"));
    // nothing cascaded away with the old table
    for (const char* table : {"session_params", "samples", "metrics"}) {
      QCOMPARE(QueryInt(db, (std::string("SELECT count(*) FROM ") + table).c_str()), int64_t{4});
    }
    QCOMPARE(QueryInt(db, "SELECT count(*) FROM events"), int64_t{6});
    QCOMPARE(QueryInt(db, "PRAGMA foreign_keys"), int64_t{1});  // on again after migrating
    QCOMPARE(QueryText(db, "SELECT group_concat(name) FROM sqlite_schema WHERE type = 'index' AND "
                           "tbl_name = 'sessions' AND name LIKE 'sessions_%'"),
             std::string("sessions_patient,sessions_protocol,sessions_status"));
    // each change audited, and only those
    const auto audit = AuditLog(db).List("sessions");
    QCOMPARE(audit.size(), std::size_t{2});
    QCOMPARE(audit[0].row_id, int64_t{1});
    QCOMPARE(audit[0].change,
             std::string("status completed -> fell: the session ended with a fall"));
    QCOMPARE(audit[1].row_id, int64_t{2});
    QCOMPARE(audit[1].change, std::string("status aborted -> fell: the session ended with a fall"));
    // a deleted session still takes its rows with it (the foreign keys point at the new table)
    db.Exec("DELETE FROM sessions WHERE id = 4");
    QCOMPARE(QueryInt(db, "SELECT count(*) FROM samples WHERE session_id = 4"), int64_t{0});
  }

  void aRecorderEndsASessionAsFell() {
    QTemporaryDir dir;
    const std::string path = DbPath(dir);
    int64_t id = 0;
    {
      Database db(path);
      SessionPlan plan;
      plan.params.controller = "position";
      plan.params.duration_s = 3;
      plan.params.walking_speed_mps = 1;
      id = SessionRepository(db).CreatePlanned(plan, "tester");
    }
    SqliteRecorder recorder(path, id, "tester");
    recorder.Finish(SessionStatus::kFell, "the wearer fell");
    Database db(path);
    const SessionRecord s = SessionRepository(db).Get(id);
    QCOMPARE(s.status, SessionStatus::kFell);
    QVERIFY(!s.ended_at.empty());
    QCOMPARE(SessionStatusName(s.status), std::string_view("fell"));
    QCOMPARE(ParseSessionStatus("fell"), SessionStatus::kFell);
    // a planned session cannot "fall"
    SessionPlan plan;
    plan.params = s.params;
    const int64_t planned = SessionRepository(db).CreatePlanned(plan, "tester");
    QVERIFY_THROWS_EXCEPTION(
        DatabaseError, SessionRepository(db).Finish(planned, SessionStatus::kFell, "tester", ""));
  }
};

QTEST_GUILESS_MAIN(SessionStatusMigrationTest)
#include "session_status_migration_test.moc"
