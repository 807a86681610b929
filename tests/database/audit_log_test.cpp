// The audit log: every insert/update/delete of patients, protocols and sessions writes a row
// (who, when in ISO-8601 UTC, table, row id, what changed), and the table refuses UPDATE and
// DELETE.

#include "database/audit_log.h"

#include <QDateTime>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QtTest>
#include <string>

#include "database/database.h"
#include "database/patient_repository.h"
#include "database/protocol_repository.h"
#include "database/session_repository.h"
#include "tests/database/test_support.h"

using namespace exo;
using exo::test::DbPath;
using exo::test::MakePatient;
using exo::test::QueryInt;

namespace {

ProtocolRecord MakeProtocol() {
  ProtocolRecord p;
  p.name = "Test 2";
  p.json = R"({"name": "Test 2", "events": []})";
  ProtocolEventRow e;
  e.magnitude_n = 45;
  p.events = {e};
  return p;
}

}  // namespace

class AuditLogTest : public QObject {
  Q_OBJECT

 private slots:
  void init() {
    dir_ = std::make_unique<QTemporaryDir>();
    db_ = std::make_unique<Database>(DbPath(*dir_));
  }
  void cleanup() {
    db_.reset();
    dir_.reset();
  }

  void timestampIsIsoUtc() {
    const std::string stamp = UtcTimestamp();
    QRegularExpression iso("^\\d{4}-\\d{2}-\\d{2}T\\d{2}:\\d{2}:\\d{2}\\.\\d{3}Z$");
    QVERIFY2(iso.match(QString::fromStdString(stamp)).hasMatch(), stamp.c_str());
    const QDateTime parsed =
        QDateTime::fromString(QString::fromStdString(stamp), Qt::ISODateWithMs);
    QVERIFY(parsed.isValid());
    QVERIFY(std::abs(parsed.msecsTo(QDateTime::currentDateTimeUtc())) < 5000);
  }

  void patientChangesAreAudited() {
    PatientRepository patients(*db_);
    const int64_t id = patients.Add(MakePatient(), "alice");
    Patient p = patients.Get(id);
    p.weight_kg = 66;
    patients.Update(p, "bob");
    patients.Remove(id, "carol");

    const std::vector<AuditEntry> rows = AuditLog(*db_).List("patients", id);
    QCOMPARE(rows.size(), std::size_t{3});
    QCOMPARE(rows[0].who, std::string("alice"));
    QCOMPARE(rows[0].action, std::string("insert"));
    QCOMPARE(rows[0].change, std::string("registered patient P001"));
    QCOMPARE(rows[1].who, std::string("bob"));
    QCOMPARE(rows[1].action, std::string("update"));
    QCOMPARE(rows[1].change, std::string("patient P001: weight_kg 64.5 -> 66"));
    QCOMPARE(rows[2].who, std::string("carol"));
    QCOMPARE(rows[2].action, std::string("delete"));
    QCOMPARE(rows[2].change, std::string("deleted patient P001"));
    for (const AuditEntry& row : rows) {
      QCOMPARE(row.table_name, std::string("patients"));
      QCOMPARE(row.row_id, id);
      const QDateTime at =
          QDateTime::fromString(QString::fromStdString(row.at_utc), Qt::ISODateWithMs);
      QVERIFY2(at.isValid() && at.timeSpec() == Qt::UTC, row.at_utc.c_str());
    }
    QVERIFY(rows[0].at_utc <= rows[1].at_utc && rows[1].at_utc <= rows[2].at_utc);
  }

  void protocolAndSessionChangesAreAudited() {
    ProtocolRepository protocols(*db_);
    const int64_t protocol = protocols.Add(MakeProtocol(), "alice");
    ProtocolRecord edited = protocols.Get(protocol);
    edited.description = "five random forces";
    protocols.Update(edited, "alice");

    SessionRepository sessions(*db_);
    SessionPlan plan;
    plan.protocol_id = protocol;
    plan.params = exo::test::MakeParams();
    const int64_t session = sessions.CreatePlanned(plan, "bob");
    {
      SessionRunLock lock = sessions.MarkRunning(session, "bob");
      sessions.MarkAborted(session, "bob", "patient tired");
    }

    const std::vector<AuditEntry> p = AuditLog(*db_).List("protocols", protocol);
    QCOMPARE(p.size(), std::size_t{2});
    QCOMPARE(p[0].change, std::string("created protocol 'Test 2' (1 events)"));
    QCOMPARE(p[1].change, std::string("protocol 'Test 2': description changed"));

    const std::vector<AuditEntry> s = AuditLog(*db_).List("sessions", session);
    QCOMPARE(s.size(), std::size_t{3});
    QCOMPARE(s[0].action, std::string("insert"));
    QVERIFY2(QString::fromStdString(s[0].change).contains("controller position"),
             s[0].change.c_str());
    QCOMPARE(s[1].change, std::string("status planned -> running"));
    QCOMPARE(s[2].change, std::string("status running -> aborted: patient tired"));

    protocols.Remove(protocols.Add(
                         [] {
                           ProtocolRecord other = MakeProtocol();
                           other.name = "unused";
                           return other;
                         }(),
                         "alice"),
                     "alice");
    QCOMPARE(AuditLog(*db_).List("protocols").size(), std::size_t{4});
    QCOMPARE(AuditLog(*db_).List().size(), std::size_t{7});
  }

  void auditLogIsAppendOnly() {
    PatientRepository(*db_).Add(MakePatient(), "alice");
    const std::vector<AuditEntry> before = AuditLog(*db_).List();
    QCOMPARE(before.size(), std::size_t{1});
    for (const char* sql :
         {"UPDATE audit_log SET who = 'mallory'", "UPDATE audit_log SET change = '' WHERE id = 1",
          "DELETE FROM audit_log", "DELETE FROM audit_log WHERE id = 1"}) {
      try {
        db_->Exec(sql);
        QFAIL(sql);
      } catch (const DatabaseError& e) {
        QVERIFY2(QString(e.what()).contains("audit_log is append-only"), e.what());
      }
    }
    const std::vector<AuditEntry> after = AuditLog(*db_).List();
    QCOMPARE(after.size(), std::size_t{1});
    QCOMPARE(after[0].who, std::string("alice"));
    QCOMPARE(after[0].change, before[0].change);
  }

  void changesNeedSomeoneToBlame() {
    PatientRepository patients(*db_);
    for (const char* who : {"", "  "}) {
      try {
        patients.Add(MakePatient(), who);
        QFAIL("a change without 'who' was accepted");
      } catch (const ValidationError& e) {
        QCOMPARE(e.field(), std::string("who"));
      }
    }
    QCOMPARE(QueryInt(*db_, "SELECT count(*) FROM patients"), int64_t{0});
    QCOMPARE(QueryInt(*db_, "SELECT count(*) FROM audit_log"), int64_t{0});
  }

  void failedChangeLeavesNoAuditRow() {
    PatientRepository patients(*db_);
    patients.Add(MakePatient("P001"), "alice");
    QVERIFY_THROWS_EXCEPTION(ValidationError, patients.Add(MakePatient("P001"), "alice"));
    Patient bad = MakePatient("P002");
    bad.height_m = 7;
    QVERIFY_THROWS_EXCEPTION(ValidationError, patients.Add(bad, "alice"));
    QCOMPARE(QueryInt(*db_, "SELECT count(*) FROM audit_log"), int64_t{1});
  }

 private:
  std::unique_ptr<QTemporaryDir> dir_;
  std::unique_ptr<Database> db_;
};

QTEST_GUILESS_MAIN(AuditLogTest)
#include "audit_log_test.moc"
