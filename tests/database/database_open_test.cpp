// Opening a database: migrations from an empty file, idempotent reopen, stepwise upgrade, and
// the refusal of files that are not ours (non-SQLite, another application's, a newer schema).

#include <sqlite3.h>

#include <QFile>
#include <QTemporaryDir>
#include <QtTest>
#include <string>

#include "database/database.h"
#include "database/migrations.h"
#include "database/patient_repository.h"
#include "tests/database/test_support.h"

using namespace exo;
using exo::test::DbPath;
using exo::test::QueryInt;
using exo::test::QueryText;

namespace {

// a raw connection, to build files the way another program would
struct RawDb {
  sqlite3* db = nullptr;
  explicit RawDb(const std::string& path) { sqlite3_open(path.c_str(), &db); }
  ~RawDb() { sqlite3_close(db); }
  int Exec(const std::string& sql) {
    return sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr);
  }
};

QByteArray ReadAll(const std::string& path) {
  QFile f(QString::fromStdString(path));
  if (!f.open(QIODevice::ReadOnly)) {
    return {};
  }
  return f.readAll();
}

}  // namespace

class DatabaseOpenTest : public QObject {
  Q_OBJECT

 private slots:
  void migratesEmptyFile() {
    QTemporaryDir dir;
    Database db(DbPath(dir));
    QCOMPARE(db.schema_version(), LatestSchemaVersion());
    QVERIFY(LatestSchemaVersion() >= 2);
    QCOMPARE(QueryInt(db, "PRAGMA user_version"), int64_t{LatestSchemaVersion()});
    QCOMPARE(QueryInt(db, "PRAGMA application_id"), int64_t{Database::kApplicationId});
    QCOMPARE(QueryText(db, "PRAGMA journal_mode"), std::string("wal"));
    QCOMPARE(QueryInt(db, "PRAGMA foreign_keys"), int64_t{1});
    for (const char* table : {"patients", "protocols", "perturbation_events", "session_params",
                              "sessions", "samples", "events", "metrics", "audit_log"}) {
      Statement q =
          db.Prepare("SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name = ?");
      q.BindAll(table);
      QVERIFY(q.Step());
      QVERIFY2(q.Int64(0) == 1, table);
    }
    QCOMPARE(QueryInt(db,
                      "SELECT count(*) FROM sqlite_schema WHERE type = 'index' AND "
                      "name = 'samples_session_time'"),
             int64_t{1});
    QVERIFY(db.interrupted_at_open().empty());
  }

  void reopenIsIdempotent() {
    QTemporaryDir dir;
    const std::string path = DbPath(dir);
    int64_t objects = 0;
    int64_t id = 0;
    {
      Database db(path);
      id = PatientRepository(db).Add(exo::test::MakePatient(), "tester");
      objects = QueryInt(db, "SELECT count(*) FROM sqlite_schema");
    }
    for (int i = 0; i < 2; ++i) {
      Database db(path);
      QCOMPARE(db.schema_version(), LatestSchemaVersion());
      QCOMPARE(QueryInt(db, "SELECT count(*) FROM sqlite_schema"), objects);
      QCOMPARE(PatientRepository(db).Get(id).code, std::string("P001"));
      QCOMPARE(QueryInt(db, "SELECT count(*) FROM audit_log"), int64_t{1});
    }
  }

  void upgradesStepwiseKeepingData() {
    QTemporaryDir dir;
    const std::string path = DbPath(dir);
    {
      RawDb raw(path);
      QCOMPARE(raw.Exec(std::string(Migrations()[0].sql)), SQLITE_OK);
      QCOMPARE(raw.Exec("PRAGMA application_id = " + std::to_string(Database::kApplicationId) +
                        "; PRAGMA user_version = 1"),
               SQLITE_OK);
      QCOMPARE(raw.Exec("INSERT INTO patients (code, name, birth_year, sex, height_m, weight_kg, "
                        "affected_side, created_at, updated_at) VALUES ('OLD1', 'Old', 1950, "
                        "'male', 1.8, 80, 'none', 'x', 'x')"),
               SQLITE_OK);
    }
    Database db(path);
    QCOMPARE(db.schema_version(), LatestSchemaVersion());
    QCOMPARE(QueryInt(db, "SELECT count(*) FROM sqlite_schema WHERE name = 'sessions'"),
             int64_t{1});
    const auto old = PatientRepository(db).FindByCode("old1");
    QVERIFY(old.has_value());
    QCOMPARE(old->height_m, 1.8);
  }

  void refusesNewerSchema() {
    QTemporaryDir dir;
    const std::string path = DbPath(dir);
    const int newer = LatestSchemaVersion() + 1;
    {
      RawDb raw(path);
      QCOMPARE(raw.Exec("CREATE TABLE future (x); PRAGMA application_id = " +
                        std::to_string(Database::kApplicationId) +
                        "; PRAGMA user_version = " + std::to_string(newer)),
               SQLITE_OK);
    }
    const QByteArray before = ReadAll(path);
    QVERIFY(!before.isEmpty());
    try {
      Database db(path);
      QFAIL("a file of a newer schema was opened");
    } catch (const DatabaseError& e) {
      const std::string expected = "file " + path + " was written by a newer ExoBalance (schema " +
                                   std::to_string(newer) + ", this build supports " +
                                   std::to_string(LatestSchemaVersion()) + ")";
      QCOMPARE(std::string(e.what()), expected);
    }
    QCOMPARE(ReadAll(path), before);  // not converted to WAL, not migrated
    QVERIFY(!QFile::exists(QString::fromStdString(path + "-wal")));
  }

  void refusesNonSqliteFile() {
    QTemporaryDir dir;
    const std::string path = DbPath(dir, "notes.db");
    QByteArray text;
    for (int i = 0; i < 200; ++i) {
      text += "this is a text file, not a database\n";
    }
    {
      QFile f(QString::fromStdString(path));
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(text);
    }
    try {
      Database db(path);
      QFAIL("a text file was opened as a database");
    } catch (const DatabaseError& e) {
      qInfo("%s", e.what());
      const QString message = QString::fromUtf8(e.what());
      QVERIFY2(message.contains(QString::fromStdString(path)), e.what());
      QVERIFY2(message.contains("not an SQLite file"), e.what());
    }
    QCOMPARE(ReadAll(path), text);
  }

  void refusesAnotherApplicationsDatabase() {
    QTemporaryDir dir;
    const std::string path = DbPath(dir, "other.db");
    {
      RawDb raw(path);
      QCOMPARE(raw.Exec("CREATE TABLE contacts (name TEXT); INSERT INTO contacts VALUES ('a')"),
               SQLITE_OK);
    }
    const QByteArray before = ReadAll(path);
    try {
      Database db(path);
      QFAIL("another application's database was opened");
    } catch (const DatabaseError& e) {
      qInfo("%s", e.what());
      QVERIFY2(QString::fromUtf8(e.what()).contains("another application"), e.what());
    }
    QCOMPARE(ReadAll(path), before);
  }

  void enforcesForeignKeys() {
    QTemporaryDir dir;
    Database db(DbPath(dir));
    try {
      db.Exec("INSERT INTO sessions (patient_id, status, planned_at) VALUES (42, 'planned', 'x')");
      QFAIL("a session of a missing patient was stored");
    } catch (const DatabaseError& e) {
      QCOMPARE(e.sqlite_code(), SQLITE_CONSTRAINT_FOREIGNKEY);
    }
  }

  void errorsNameFileOperationAndCause() {
    QTemporaryDir dir;
    const std::string path = DbPath(dir);
    Database db(path);
    try {
      db.Prepare("SELECT no_such_column FROM patients");
      QFAIL("a bad statement was prepared");
    } catch (const DatabaseError& e) {
      const QString message = QString::fromUtf8(e.what());
      QVERIFY2(message.contains(QString::fromStdString(path)), e.what());
      QVERIFY2(message.contains("SELECT no_such_column FROM patients"), e.what());
      QVERIFY2(message.contains("no such column"), e.what());
    }
  }

  void transactionRollsBackUnlessCommitted() {
    QTemporaryDir dir;
    Database db(DbPath(dir));
    {
      Transaction tx(db);
      db.Exec(
          "INSERT INTO protocols (name, json, event_count, created_at, updated_at) "
          "VALUES ('a', '{}', 0, 'x', 'x')");
      {
        Transaction inner(db);  // a savepoint
        db.Exec(
            "INSERT INTO protocols (name, json, event_count, created_at, updated_at) "
            "VALUES ('b', '{}', 0, 'x', 'x')");
      }
      QCOMPARE(QueryInt(db, "SELECT count(*) FROM protocols"), int64_t{1});
    }
    QCOMPARE(QueryInt(db, "SELECT count(*) FROM protocols"), int64_t{0});
    QVERIFY(db.InAutocommit());
    {
      Transaction tx(db);
      db.Exec(
          "INSERT INTO protocols (name, json, event_count, created_at, updated_at) "
          "VALUES ('c', '{}', 0, 'x', 'x')");
      tx.Commit();
    }
    QCOMPARE(QueryInt(db, "SELECT count(*) FROM protocols"), int64_t{1});
  }
};

QTEST_GUILESS_MAIN(DatabaseOpenTest)
#include "database_open_test.moc"
