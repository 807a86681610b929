// The clinic's commands of issue 20 as a user runs them (QProcess) against real SQLite files:
// the default database in $XDG_DATA_HOME (owner-only), --db before or after the subcommand,
// dtw on number lists and CSV columns, export --format mot (OpenSim's header, names, signs),
// pseudonymised exports and --identified with its audit row, import of an export bundle
// (export -> import -> export equal except ids), and bad input: exit 2, a message naming the
// problem, the database unchanged.
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QtTest>

#include <sys/stat.h>

#include <cmath>

#include "database/audit_log.h"
#include "database/database.h"
#include "database/patient_repository.h"
#include "database/session_repository.h"
#include "tests/app/cli_process.h"

namespace {

using Result = exo::test::CliResult;
using exo::test::Cli;
using exo::test::Describe;

QString WriteText(const QString& path, const QString& text) {
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate)) return {};
  f.write(text.toUtf8());
  return path;
}

QByteArray ReadAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

QJsonObject ReadJson(const QString& path) { return QJsonDocument::fromJson(ReadAll(path)).object(); }

unsigned Mode(const QString& path) {
  struct stat st {};
  if (::stat(QFile::encodeName(path).constData(), &st) != 0) return 0;
  return st.st_mode & 0777;
}

// the bundle without the ids that differ between databases
QJsonObject WithoutIds(QJsonObject bundle) {
  QJsonObject session = bundle["session"].toObject();
  for (const char* key : {"id", "patient_id", "protocol_id"}) session.remove(key);
  bundle["session"] = session;
  QJsonObject params = bundle["params"].toObject();
  params.remove("session_id");
  bundle["params"] = params;
  return bundle;
}

// what a failed command must leave as it was: the rows of every table of the clinical record
QString Fingerprint(const QString& db_path) {
  exo::Database db(db_path.toStdString());
  QString s;
  for (const char* table : {"patients", "protocols", "sessions", "samples", "events", "metrics",
                            "audit_log"}) {
    exo::Statement q = db.Prepare(std::string("SELECT count(*), coalesce(max(id), 0) FROM ") + table);
    q.Step();
    s += QString("%1 %2/%3; ").arg(table).arg(q.Int64(0)).arg(q.Int64(1));
  }
  return s;
}

constexpr const char* kName = "Ottilie Quenstedt";  // in no other field of a bundle
constexpr const char* kBirthYear = "1937";

}  // namespace

class ClinicCliTest : public QObject {
  Q_OBJECT

 private:
  QTemporaryDir dir_{exo::test::ScratchTemplate(QStringLiteral("clinic-cli"))};
  QString default_db_;
  qint64 session_ = 0;        // a session with samples, of patient Q1
  qint64 empty_session_ = 0;  // a planned session: no samples

  QString Path(const QString& name) const { return dir_.filePath(name); }

  Result MustRun(const QStringList& args) {
    const Result r = Cli(args);
    if (r.code != 0) qWarning("%s", qPrintable(Describe(r)));
    return r;
  }

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    // children inherit it: the default database lives under the scratch folder
    qputenv("XDG_DATA_HOME", QFile::encodeName(Path("xdg")));
    default_db_ = Path("xdg/exobalance/exobalance.db");
    const Result p = MustRun({"patient", "add", "--code", "Q1", "--name", kName, "--birth-year",
                              kBirthYear, "--sex", "female", "--height-m", "1.64", "--weight-kg",
                              "58", "--notes", "lives alone", "--by", "tester"});
    QCOMPARE(p.code, 0);
    QVERIFY2(QFile::exists(default_db_), qPrintable(p.out));
    const Result s = MustRun({"session", "run", "--patient", "Q1", "--controller", "bdmg",
                              "--protocol", EXO_RESOURCE_DIR "/protocols/experiment1.json",
                              "--seconds", "1", "--seed", "3", "--by", "tester", "--json"});
    QCOMPARE(s.code, 0);
    session_ = QJsonDocument::fromJson(s.out.toUtf8()).object().value("session_id").toInteger();
    QVERIFY(session_ > 0);
    exo::Database db(default_db_.toStdString());
    exo::SessionPlan plan;
    plan.patient_id = exo::PatientRepository(db).FindByCode("Q1")->id;
    plan.params.controller = "position";
    plan.params.duration_s = 5;
    empty_session_ = exo::SessionRepository(db).CreatePlanned(plan, "tester");
  }

  void defaultDatabaseIsOwnerOnly() {
    QCOMPARE(Mode(default_db_), 0600u);
    QCOMPARE(Mode(Path("xdg/exobalance")), 0700u);
  }

  void dbBeforeOrAfterTheSubcommand() {
    const Result plain = MustRun({"session", "list", "--json"});
    QCOMPARE(plain.code, 0);
    QCOMPARE(QJsonDocument::fromJson(plain.out.toUtf8()).array().size(), 2);
    for (const QStringList& args :
         {QStringList{"--db", default_db_, "session", "list", "--json"},
          QStringList{"session", "--db", default_db_, "list", "--json"},
          QStringList{"session", "list", "--json", "--db", default_db_}}) {
      const Result r = MustRun(args);
      QCOMPARE(r.code, 0);
      QCOMPARE(r.out, plain.out);
    }
    const Result twice = Cli({"--db", default_db_, "session", "list", "--db", default_db_});
    QCOMPARE(twice.code, 2);
    QVERIFY2(twice.err.contains("--db"), qPrintable(Describe(twice)));
  }

  void dtwOfNumberListsAndCsvColumns() {
    // b is a delayed by one sample: 0 warped (path of 6 pairs), 0+1+1+1+0 = 3 on the diagonal
    const QString a = WriteText(Path("a.txt"), "0\n0\n1\n\n2\n3\n");
    const QString b = WriteText(Path("b.txt"), "0\n1\n2\n3\n3\n");
    Result r = MustRun({"dtw", a, b, "--json"});
    QCOMPARE(r.code, 0);
    QJsonObject j = QJsonDocument::fromJson(r.out.toUtf8()).object();
    QCOMPARE(j["distance"].toDouble(), 0.0);
    QVERIFY(j["window"].isNull());
    QCOMPARE(j["path_length"].toInt(), 6);
    r = MustRun({"dtw", "--window", "0", a, b, "--json"});
    j = QJsonDocument::fromJson(r.out.toUtf8()).object();
    QCOMPARE(j["distance"].toDouble(), 3.0);
    QCOMPARE(j["window"].toInt(), 0);
    QCOMPARE(j["path_length"].toInt(), 5);
    const QString ca = WriteText(Path("a.csv"), "t,\"knee, right\"\n0,0\n1,0\n2,1\n3,2\n4,3\n");
    const QString cb = WriteText(Path("b.csv"), "\"knee, right\",t\n0,0\n1,1\n2,2\n3,3\n3,4\n");
    r = MustRun({"dtw", ca, cb, "--column", "t", "--json"});  // t: 0..4 against 0..4
    QCOMPARE(QJsonDocument::fromJson(r.out.toUtf8()).object()["distance"].toDouble(), 0.0);
    r = MustRun({"dtw", ca, cb, "--column", "knee, right", "--window", "0", "--json"});
    QCOMPARE(QJsonDocument::fromJson(r.out.toUtf8()).object()["distance"].toDouble(), 3.0);
    r = MustRun({"dtw", a, b});
    QVERIFY2(r.out.startsWith("distance 0 "), qPrintable(r.out));
  }

  void motHasOpenSimsHeaderNamesAndSigns() {
    const QString mot = Path("s.mot"), json = Path("s.json");
    QCOMPARE(MustRun({"export", "--session", QString::number(session_), "--format", "mot", "--out", mot}).code, 0);
    QCOMPARE(MustRun({"export", "--session", QString::number(session_), "--format", "json",
                      "--degrees", "--out", json}).code, 0);
    const QStringList lines = QString::fromUtf8(ReadAll(mot)).split('\n', Qt::SkipEmptyParts);
    const QJsonObject bundle = ReadJson(json);
    const int n = bundle["sample_count"].toInt();
    QVERIFY(n > 10);
    QCOMPARE(lines.size(), 6 + 1 + n);
    QCOMPARE(lines[1], QString("version=1"));
    QCOMPARE(lines[2], QString("nRows=%1").arg(n));
    QCOMPARE(lines[3], QString("nColumns=5"));
    QCOMPARE(lines[4], QString("inDegrees=yes"));
    QCOMPARE(lines[5], QString("endheader"));
    QCOMPARE(lines[6], QString("time\thip_flexion_r\thip_flexion_l\tknee_angle_r\tknee_angle_l"));
    // gait2392: hip flexion positive in flexion (model hip_y > 0 is extension), knee_angle
    // negative in flexion (model knee_y > 0 is flexion): both are minus the model angle
    const QJsonObject samples = bundle["samples"].toObject();
    const char* model[] = {"q_right_hip_deg", "q_left_hip_deg", "q_right_knee_deg", "q_left_knee_deg"};
    for (int row : {0, n / 2, n - 1}) {
      const QStringList f = lines[7 + row].split('\t');
      QCOMPARE(f.size(), 5);
      QCOMPARE(f[0].toDouble(), samples["time_s"].toArray()[row].toDouble());
      for (int k = 0; k < 4; ++k) {
        const double expected = -samples[model[k]].toArray()[row].toDouble();
        QVERIFY2(std::abs(f[1 + k].toDouble() - expected) < 1e-9,
                 qPrintable(QString("row %1 %2: %3 vs %4").arg(row).arg(model[k]).arg(f[1 + k]).arg(expected)));
      }
    }
    QCOMPARE(Mode(mot), 0600u);
  }

  void exportsArePseudonymisedUnlessIdentified() {
    const QString plain = Path("plain.json"), named = Path("named.json"), csv = Path("plain.csv");
    const QString id = QString::number(session_);
    QCOMPARE(MustRun({"export", "--session", id, "--format", "json", "--out", plain, "--by", "dr-p"}).code, 0);
    QCOMPARE(MustRun({"export", "--session", id, "--format", "csv", "--out", csv, "--by", "dr-p"}).code, 0);
    QCOMPARE(MustRun({"export", "--session", id, "--format", "json", "--identified", "--out", named,
                      "--by", "dr-i"}).code, 0);
    for (const QString& f : {plain, csv, Path("plain.params.csv"), Path("plain.events.csv"),
                             Path("plain.metrics.csv")}) {
      const QByteArray text = ReadAll(f);
      QVERIFY2(!text.isEmpty(), qPrintable(f));
      QVERIFY2(!text.contains(kName) && !text.contains("lives alone"), qPrintable(f));
      QCOMPARE(Mode(f), 0600u);
    }
    const QJsonObject p = ReadJson(plain)["patient"].toObject();
    QCOMPARE(p["code"].toString(), QString("Q1"));
    QVERIFY(!p.contains("name") && !p.contains("birth_year") && !p.contains("notes"));
    QCOMPARE(ReadJson(plain)["identified"].toBool(), false);
    const QJsonObject q = ReadJson(named)["patient"].toObject();
    QCOMPARE(q["name"].toString(), QString(kName));
    QCOMPARE(q["birth_year"].toInt(), QString(kBirthYear).toInt());
    QCOMPARE(Mode(named), 0600u);
    // the audit log says who exported what
    exo::Database db(default_db_.toStdString());
    std::vector<exo::AuditEntry> exports;
    for (const exo::AuditEntry& e : exo::AuditLog(db).List("sessions", session_)) {
      if (e.action == "export") exports.push_back(e);
    }
    QVERIFY(exports.size() >= 3);
    const exo::AuditEntry& last = exports.back();
    QCOMPARE(QString::fromStdString(last.who), QString("dr-i"));
    QVERIFY2(last.change.find("identified") != std::string::npos &&
                 last.change.find("named.json") != std::string::npos, last.change.c_str());
    const exo::AuditEntry& first = exports[exports.size() - 3];
    QCOMPARE(QString::fromStdString(first.who), QString("dr-p"));
    QVERIFY2(first.change.find("pseudonymised") != std::string::npos, first.change.c_str());
  }

  void importRoundTripsExceptIds() {
    const QString id = QString::number(session_);
    // a pseudonymised bundle goes to a database that knows the patient's code
    const QString bundle = Path("rt.json"), again = Path("rt-again.json"), target = Path("target.db");
    QCOMPARE(MustRun({"export", "--session", id, "--format", "json", "--out", bundle}).code, 0);
    QCOMPARE(MustRun({"patient", "add", "--db", target, "--code", "Q1", "--name", "Someone",
                      "--birth-year", "1950", "--sex", "female", "--height-m", "1.64",
                      "--weight-kg", "58"}).code, 0);
    Result r = MustRun({"import", bundle, "--db", target, "--json"});
    QCOMPARE(r.code, 0);
    const QJsonObject imported = QJsonDocument::fromJson(r.out.toUtf8()).object();
    QCOMPARE(imported["protocol_added"].toBool(), true);
    QCOMPARE(imported["patient_added"].toBool(), false);
    QCOMPARE(MustRun({"export", "--db", target, "--session",
                      QString::number(imported["session_id"].toInteger()), "--format", "json",
                      "--out", again}).code, 0);
    QCOMPARE(WithoutIds(ReadJson(again)), WithoutIds(ReadJson(bundle)));
    // an identified bundle registers its patient in a database that lacks it
    const QString named = Path("rt-named.json"), named_again = Path("rt-named-again.json");
    const QString fresh = Path("fresh.db");
    QCOMPARE(MustRun({"export", "--session", id, "--format", "json", "--identified", "--out", named}).code, 0);
    QCOMPARE(MustRun({"protocol", "import", "--db", fresh, "--file",
                      EXO_RESOURCE_DIR "/protocols/experiment2.json"}).code, 0);
    r = MustRun({"--db", fresh, "import", named, "--json"});
    QCOMPARE(r.code, 0);
    QCOMPARE(QJsonDocument::fromJson(r.out.toUtf8()).object()["patient_added"].toBool(), true);
    QCOMPARE(MustRun({"export", "--db", fresh, "--session", "1", "--format", "json", "--identified",
                      "--out", named_again}).code, 0);
    QCOMPARE(WithoutIds(ReadJson(named_again)), WithoutIds(ReadJson(named)));
  }

  void badInputExitsTwoAndChangesNothing_data() {
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QStringList>("mentions");
    const QString id = QString::number(session_);
    const QString bundle = Path("good.json");
    QCOMPARE(MustRun({"export", "--session", id, "--format", "json", "--out", bundle}).code, 0);
    QJsonObject newer = ReadJson(bundle);
    newer["format"] = "exobalance-session-export-2";
    WriteText(Path("newer.json"), QJsonDocument(newer).toJson());
    QJsonObject short_column = ReadJson(bundle);
    QJsonObject samples = short_column["samples"].toObject();
    QJsonArray q = samples["q_right_knee_rad"].toArray();
    q.removeLast();
    samples["q_right_knee_rad"] = q;
    short_column["samples"] = samples;
    WriteText(Path("short.json"), QJsonDocument(short_column).toJson());
    QJsonObject stranger = ReadJson(bundle);
    QJsonObject patient = stranger["patient"].toObject();
    patient["code"] = "NOBODY";
    stranger["patient"] = patient;
    WriteText(Path("stranger.json"), QJsonDocument(stranger).toJson());
    QJsonObject no_session = ReadJson(bundle);
    no_session.remove("session");
    WriteText(Path("no-session.json"), QJsonDocument(no_session).toJson());
    WriteText(Path("truncated.json"), QString::fromUtf8(ReadAll(bundle).left(500)));
    const QString a = WriteText(Path("bad-a.txt"), "1\n2\nthree\n4\n");
    const QString b = WriteText(Path("bad-b.txt"), "1\n2\n3\n");
    const QString csv = WriteText(Path("bad.csv"), "t,x\n0,1\n1,2\n");

    QTest::newRow("unknown patient: session run")
        << QStringList{"session", "run", "--patient", "NOBODY", "--controller", "bdmg", "--seconds", "1"}
        << QStringList{"NOBODY"};
    QTest::newRow("unknown patient: session list") << QStringList{"session", "list", "--patient", "NOBODY"}
                                                   << QStringList{"NOBODY"};
    QTest::newRow("unknown patient: patient show") << QStringList{"patient", "show", "--code", "NOBODY"}
                                                   << QStringList{"NOBODY"};
    QTest::newRow("unknown patient: patient edit")
        << QStringList{"patient", "edit", "--code", "NOBODY", "--weight-kg", "70"} << QStringList{"NOBODY"};
    QTest::newRow("unknown patient: import") << QStringList{"import", Path("stranger.json")}
                                             << QStringList{"NOBODY", "--identified"};
    QTest::newRow("malformed bundle: not JSON") << QStringList{"import", Path("truncated.json")}
                                                << QStringList{"truncated.json", "JSON"};
    QTest::newRow("malformed bundle: no session") << QStringList{"import", Path("no-session.json")}
                                                  << QStringList{"no-session.json", "session"};
    QTest::newRow("malformed bundle: short column") << QStringList{"import", Path("short.json")}
                                                    << QStringList{"q_right_knee_rad", "sample_count"};
    QTest::newRow("newer bundle") << QStringList{"import", Path("newer.json")}
                                  << QStringList{"version 2", "newer"};
    QTest::newRow("mot without samples")
        << QStringList{"export", "--session", QString::number(empty_session_), "--format", "mot",
                       "--out", Path("empty.mot")}
        << QStringList{"no samples", QString("session %1").arg(empty_session_)};
    QTest::newRow("csv column that does not exist") << QStringList{"dtw", csv, csv, "--column", "knee"}
                                                    << QStringList{"'knee'", "t, x"};
    QTest::newRow("non-numeric dtw line") << QStringList{"dtw", a, b}
                                          << QStringList{"bad-a.txt line 3", "'three'"};
    QTest::newRow("dtw: one file") << QStringList{"dtw", a} << QStringList{"A B"};
    QTest::newRow("unknown option") << QStringList{"export", "--session", id, "--colour", "red"}
                                    << QStringList{"--colour", "usage: exobalance-cli export"};
    QTest::newRow("unknown format") << QStringList{"export", "--session", id, "--format", "xls", "--out",
                                                   Path("x.xls")}
                                    << QStringList{"xls", "mot"};
  }
  void badInputExitsTwoAndChangesNothing() {
    QFETCH(QStringList, args);
    QFETCH(QStringList, mentions);
    const QString before = Fingerprint(default_db_);
    const QStringList files_before = QDir(dir_.path()).entryList(QDir::Files);
    const Result r = Cli(args);
    QVERIFY2(r.code == 2, qPrintable(Describe(r)));
    for (const QString& m : mentions) {
      QVERIFY2(r.err.contains(m), qPrintable(QString("stderr does not name '%1'\n%2").arg(m, Describe(r))));
    }
    QCOMPARE(Fingerprint(default_db_), before);
    QCOMPARE(QDir(dir_.path()).entryList(QDir::Files), files_before);
  }
};

QTEST_GUILESS_MAIN(ClinicCliTest)
#include "clinic_cli_test.moc"
