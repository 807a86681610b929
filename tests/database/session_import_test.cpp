// A finished session copied whole into another database (StoreSessionCopy, the store of
// `exobalance-cli import`), the audit log's 'export' action (migration 5), and the owner-only
// database file; against real SQLite files.
#include <QTemporaryDir>
#include <QtTest>

#include <sys/stat.h>

#include "database/audit_log.h"
#include "database/database.h"
#include "database/database_location.h"
#include "database/metric_repository.h"
#include "database/patient_repository.h"
#include "database/sample_repository.h"
#include "database/session_import.h"
#include "database/session_repository.h"
#include "tests/database/test_support.h"

namespace {

exo::SessionCopy MakeCopy(std::optional<int64_t> patient_id) {
  exo::SessionCopy c;
  c.record.patient_id = patient_id;
  c.record.status = exo::SessionStatus::kFell;
  c.record.params = exo::test::MakeParams();
  c.record.planned_at = "2026-01-02T03:04:05.006Z";
  c.record.started_at = "2026-01-02T03:04:06.000Z";
  c.record.ended_at = "2026-01-02T03:04:16.500Z";
  c.record.run_by = "therapist";
  c.record.notes = "second visit";
  c.record.dropped_samples = 2;
  for (int i = 0; i < 20; ++i) c.samples.emplace_back(i < 10 ? i : i + 2, exo::test::MakeSample(i));
  c.events.push_back(exo::SessionEvent::Make(1.5, exo::EventType::kFall, "fell", 7, 2.5));
  c.metrics.push_back({"distance", 3.25, "m"});
  return c;
}

int64_t Count(const exo::Database& db, const char* table) {
  exo::Statement q = db.Prepare(std::string("SELECT count(*) FROM ") + table);
  q.Step();
  return q.Int64(0);
}

}  // namespace

class SessionImportTest : public QObject {
  Q_OBJECT

 private slots:
  void storesEveryPartWithItsTimestamps() {
    QTemporaryDir dir;
    exo::Database db(exo::test::DbPath(dir));
    const int64_t patient = exo::PatientRepository(db).Add(exo::test::MakePatient(), "tester");
    const exo::SessionCopy copy = MakeCopy(patient);
    const int64_t id = exo::StoreSessionCopy(db, copy, "importer", "imported session 9 of b.json");
    const exo::SessionRecord r = exo::SessionRepository(db).Get(id);
    QCOMPARE(r.status, exo::SessionStatus::kFell);
    QCOMPARE(r.planned_at, copy.record.planned_at);
    QCOMPARE(r.started_at, copy.record.started_at);
    QCOMPARE(r.ended_at, copy.record.ended_at);
    QCOMPARE(r.run_by, copy.record.run_by);
    QCOMPARE(r.notes, copy.record.notes);
    QCOMPARE(r.dropped_samples, int64_t{2});
    QCOMPARE(r.params.seed, copy.record.params.seed);
    QCOMPARE(r.patient_id, std::optional<int64_t>(patient));
    exo::SampleRepository samples(db);
    QCOMPARE(samples.ReadTicks(id).size(), std::size_t{20});
    QCOMPARE(samples.ReadTicks(id)[10], int64_t{12});  // the gap of dropped samples kept
    QCOMPARE(samples.ReadSamples(id)[19].q, copy.samples[19].second.q);
    QCOMPARE(samples.ReadEvents(id).size(), std::size_t{1});
    QCOMPARE(exo::MetricRepository(db).Read(id)[0].value, 3.25);
    const std::vector<exo::AuditEntry> audit = exo::AuditLog(db).List("sessions", id);
    QCOMPARE(audit.size(), std::size_t{1});
    QCOMPARE(audit[0].who, std::string("importer"));
    QCOMPARE(audit[0].action, std::string("insert"));
  }

  void refusesWhatItCannotStoreAndWritesNothing() {
    QTemporaryDir dir;
    exo::Database db(exo::test::DbPath(dir));
    exo::SessionCopy unknown_patient = MakeCopy(4711);
    QVERIFY_THROWS_EXCEPTION(exo::ValidationError,
                             exo::StoreSessionCopy(db, unknown_patient, "importer", "x"));
    exo::SessionCopy running = MakeCopy(std::nullopt);
    running.record.status = exo::SessionStatus::kRunning;
    QVERIFY_THROWS_EXCEPTION(exo::ValidationError, exo::StoreSessionCopy(db, running, "importer", "x"));
    exo::SessionCopy duplicate_tick = MakeCopy(std::nullopt);
    duplicate_tick.samples[5].first = duplicate_tick.samples[4].first;
    QVERIFY_THROWS_EXCEPTION(exo::DatabaseError,
                             exo::StoreSessionCopy(db, duplicate_tick, "importer", "x"));
    for (const char* table : {"sessions", "session_params", "samples", "events", "metrics", "audit_log"}) {
      QVERIFY2(Count(db, table) == 0, table);
    }
  }

  void auditLogTakesExportsAndStaysAppendOnly() {
    QTemporaryDir dir;
    exo::Database db(exo::test::DbPath(dir));
    const int64_t patient = exo::PatientRepository(db).Add(exo::test::MakePatient(), "tester");
    exo::AuditLog(db).Append("dr-x", "sessions", 1, "export", "json, identified -> /tmp/b.json");
    const std::vector<exo::AuditEntry> rows = exo::AuditLog(db).List();
    QCOMPARE(rows.size(), std::size_t{2});
    QCOMPARE(rows[0].row_id, patient);
    QCOMPARE(rows[1].action, std::string("export"));
    QVERIFY_THROWS_EXCEPTION(exo::DatabaseError, db.Exec("UPDATE audit_log SET who = 'y'"));
    QVERIFY_THROWS_EXCEPTION(exo::DatabaseError, db.Exec("DELETE FROM audit_log"));
    QVERIFY_THROWS_EXCEPTION(exo::DatabaseError,
                             exo::AuditLog(db).Append("dr-x", "sessions", 1, "print", "x"));
  }

  void newDatabaseFilesAreOwnerOnly() {
    QTemporaryDir dir;
    const std::string path = exo::test::DbPath(dir);
    const mode_t old_mask = ::umask(0022);  // a umask that would let others read
    {
      exo::Database db(path);
      exo::PatientRepository(db).Add(exo::test::MakePatient(), "tester");
    }
    ::umask(old_mask);
    struct stat st {};
    QCOMPARE(::stat(path.c_str(), &st), 0);
    QCOMPARE(st.st_mode & 0777, mode_t{0600});
  }
};

QTEST_GUILESS_MAIN(SessionImportTest)
#include "session_import_test.moc"
