// The clinical-record commands of exobalance-cli as a user runs them (QProcess) against real
// SQLite files: patient/protocol registration, session run (samples, events, metrics stored,
// status completed, or fell when the wearer fell), session list/show, report (PDF + CSV with the
// Table 11 rows), export (CSV header and rows, --degrees, JSON), and every error exits 2 and
// writes nothing.
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include "tests/app/cli_process.h"

#include <cmath>
#include <numbers>

#include "database/database.h"
#include "database/metric_repository.h"
#include "database/sample_repository.h"
#include "database/session_repository.h"

namespace {

using Result = exo::test::CliResult;
using exo::test::Cli;
using exo::test::Describe;

QString ScratchTemplate() { return exo::test::ScratchTemplate(QStringLiteral("session-cli")); }

QString Protocol(const char* name) {
  return QStringLiteral(EXO_RESOURCE_DIR "/protocols/") + QString::fromLatin1(name);
}

QStringList Lines(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
}

}  // namespace

class SessionCliTest : public QObject {
  Q_OBJECT

 private:
  QTemporaryDir dir_{ScratchTemplate()};
  QString db_;

  Result MustRun(const QStringList& args) {
    const Result r = Cli(args);
    if (r.code != 0) qWarning("%s", qPrintable(Describe(r)));
    return r;
  }

  // a session of the demo patient: returns its id (0 on failure)
  qint64 RunSession(const QString& controller, const QString& protocol, int seed) {
    const Result r = MustRun({"session", "run", "--db", db_, "--patient", "P001", "--protocol",
                              protocol, "--controller", controller, "--seconds", "1.5", "--seed",
                              QString::number(seed), "--by", "tester", "--json"});
    if (r.code != 0) return 0;
    return QJsonDocument::fromJson(r.out.toUtf8()).object().value("session_id").toInteger();
  }

  qint64 SessionCount() {
    exo::Database db(db_.toStdString());
    return static_cast<qint64>(exo::SessionRepository(db).ListAll().size());
  }

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    db_ = dir_.filePath("clinic.db");
    const Result p = MustRun({"patient", "add", "--db", db_, "--code", "P001", "--name", "Demo Patient",
                              "--birth-year", "1975", "--sex", "female", "--height-m", "1.68",
                              "--weight-kg", "64", "--thigh-m", "0.42", "--affected-side", "left",
                              "--by", "tester"});
    QCOMPARE(p.code, 0);
    QCOMPARE(MustRun({"protocol", "import", "--db", db_, "--file", Protocol("test1.json"), "--by", "tester"}).code, 0);
  }

  void listsPatientsAndProtocols() {
    const Result p = MustRun({"patient", "list", "--db", db_, "--json"});
    QCOMPARE(p.code, 0);
    const QJsonArray patients = QJsonDocument::fromJson(p.out.toUtf8()).array();
    QCOMPARE(patients.size(), 1);
    QCOMPARE(patients[0].toObject().value("code").toString(), QString("P001"));
    QCOMPARE(patients[0].toObject().value("affected_side").toString(), QString("left"));
    const Result q = MustRun({"protocol", "list", "--db", db_, "--json"});
    QCOMPARE(q.code, 0);
    const QJsonArray protocols = QJsonDocument::fromJson(q.out.toUtf8()).array();
    QCOMPARE(protocols.size(), 1);
    QCOMPARE(protocols[0].toObject().value("name").toString(), QString("Test 1"));
    const QJsonObject event = protocols[0].toObject().value("events").toArray()[0].toObject();
    QCOMPARE(event.value("trigger_kind").toString(), QString("joint_angle"));
    QCOMPARE(event.value("trigger_joint").toString(), QString("left_hip"));
    QCOMPARE(event.value("segment").toString(), QString("left_thigh"));
  }

  void sessionRunStoresSamplesEventsMetrics() {
    const Result r = MustRun({"session", "run", "--db", db_, "--patient", "P001", "--protocol", "Test 1",
                              "--controller", "admittance", "--seconds", "1.5", "--seed", "7",
                              "--phase", "0.1", "--notes", "first run", "--json"});
    QCOMPARE(r.code, 0);
    const QJsonObject j = QJsonDocument::fromJson(r.out.toUtf8()).object();
    const qint64 id = j.value("session_id").toInteger();
    QVERIFY(id > 0);
    // seeded: the same run every time, and this one falls at 1.38 s; a fall is its own status,
    // never 'completed'
    QCOMPARE(j.value("outcome").toString(), QString("fallen"));
    QCOMPARE(j.value("status").toString(), QString("fell"));
    const QJsonObject metrics = j.value("metrics").toObject();
    QVERIFY(metrics.contains("support_pct_100"));
    QCOMPARE(metrics.value("support_pct_100").toObject().value("unit").toString(), QString("%"));
    QVERIFY(metrics.contains("cart_table_support_pct_100"));
    // Table 11 (foot pressure) and the cart-table ZMP's shares, also at the top level
    QCOMPARE(j.value("zmp_support_pct").toObject().value("100").toDouble(),
             metrics.value("support_pct_100").toObject().value("value").toDouble());
    QCOMPARE(j.value("cart_table_zmp_support_pct").toObject().value("100").toDouble(),
             metrics.value("cart_table_support_pct_100").toObject().value("value").toDouble());

    exo::Database db(db_.toStdString());
    const exo::SessionRecord s = exo::SessionRepository(db).Get(id);
    QCOMPARE(s.status, exo::SessionStatus::kFell);
    QCOMPARE(s.params.controller, std::string("admittance"));
    QCOMPARE(s.params.seed, uint64_t{7});
    QCOMPARE(*s.params.duration_s, 1.5);
    QCOMPARE(s.notes, std::string("first run"));
    QVERIFY(s.patient_id.has_value() && s.protocol_id.has_value());
    exo::SampleRepository samples(db);
    const int64_t n = samples.CountSamples(id);
    QVERIFY(n > 10);
    QCOMPARE(qint64(n), j.value("samples_written").toInteger());
    const auto events = samples.ReadEvents(id);
    QVERIFY(!events.empty());
    QCOMPARE(events.front().type, exo::EventType::kInfo);  // the run settings (start phase)
    QCOMPARE(events.front().value, 0.1);
    const auto stored = exo::MetricRepository(db).Read(id);
    QVERIFY(stored.size() > 20);
    bool has_samples = false;
    for (const auto& m : stored) {
      if (m.name == "samples") {
        has_samples = true;
        QCOMPARE(m.value, double(n));
      }
    }
    QVERIFY(has_samples);

    const Result show = MustRun({"session", "show", "--db", db_, "--id", QString::number(id), "--json"});
    QCOMPARE(show.code, 0);
    const QJsonObject sj = QJsonDocument::fromJson(show.out.toUtf8()).object();
    QCOMPARE(sj.value("status").toString(), QString("fell"));
    QCOMPARE(sj.value("samples").toInteger(), qint64(n));
    QCOMPARE(sj.value("protocol").toObject().value("name").toString(), QString("Test 1"));
    const Result list = MustRun({"session", "list", "--db", db_, "--patient", "P001", "--json"});
    QCOMPARE(list.code, 0);
    bool found = false;
    for (const QJsonValue& v : QJsonDocument::fromJson(list.out.toUtf8()).array()) {
      found |= v.toObject().value("id").toInteger() == id;
    }
    QVERIFY(found);
  }

  // a protocol given as a file is imported once and then found by its name
  void sessionRunTakesAProtocolFile() {
    const qint64 before = SessionCount();
    QVERIFY(RunSession("position", Protocol("compliance_check.json"), 3) > 0);
    QVERIFY(RunSession("position", Protocol("compliance_check.json"), 4) > 0);
    QCOMPARE(SessionCount(), before + 2);
    const Result q = MustRun({"protocol", "list", "--db", db_, "--json"});
    QCOMPARE(QJsonDocument::fromJson(q.out.toUtf8()).array().size(), 2);
  }

  void reportWritesPdfAndCsv() {
    QList<qint64> ids;
    for (const char* c : {"position", "admittance"}) {
      for (int seed = 1; seed <= 2; ++seed) ids << RunSession(c, "Test 1", seed);
    }
    QStringList list;
    for (qint64 id : ids) {
      QVERIFY(id > 0);
      list << QString::number(id);
    }
    const QString pdf = dir_.filePath("report.pdf"), csv = dir_.filePath("report.csv");
    const Result r = MustRun({"report", "--db", db_, "--sessions", list.join(','), "--span", "0.6:1.2",
                              "--pdf", pdf, "--csv", csv});
    QCOMPARE(r.code, 0);
    QFile f(pdf);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QByteArray bytes = f.readAll();
    QVERIFY(bytes.startsWith("%PDF"));
    QVERIFY2(bytes.size() > 10000, qPrintable(QString::number(bytes.size())));
    QVERIFY(!QFile::exists(pdf + ".part"));
    const QStringList lines = Lines(csv);
    QString header;
    for (const QString& l : lines) {
      if (l.startsWith("section,")) header = l;
    }
    QVERIFY2(header.contains("position mean") && header.contains("admittance sd"), qPrintable(header));
    for (int k : {20, 40, 60, 80, 100}) {
      const QString prefix = QString("table11,support_domain_%1,%,").arg(k);
      bool found = false;
      for (const QString& l : lines) {
        if (l.startsWith(prefix)) {
          found = true;
          QCOMPARE(l.split(',').size(), 3 + 2 * 3);  // two controllers: mean, sd, n
          QCOMPARE(l.split(',')[5], QString("2"));   // n = 2 trials of position
        }
      }
      QVERIFY2(found, qPrintable(prefix));
    }
    QVERIFY(lines.filter(QRegularExpression("^dtw_span_0.6_1.2s,left_hip,rad,")).size() == 1);
    QVERIFY(lines.filter(QRegularExpression("^force_response,time_to_below_10N,s,")).size() == 1);
    QVERIFY(lines.filter(QRegularExpression("^tracking_error,right_knee,rad,")).size() == 1);
  }

  void reportProgressOfAPatient() {
    // P001's sessions so far (earlier test functions ran them), by date
    exo::Database db(db_.toStdString());
    const auto p001 = exo::SessionRepository(db).ListAll();
    int ran = 0;
    for (const auto& s : p001) ran += s.patient_id && exo::MetricRepository(db).Read(s.id).size() > 0;
    QVERIFY(ran >= 4);
    const QString pdf = dir_.filePath("progress.pdf"), csv = dir_.filePath("progress.csv");
    const Result r = MustRun({"report", "progress", "--db", db_, "--patient", "P001", "--pdf", pdf,
                              "--csv", csv});
    QCOMPARE(r.code, 0);
    QVERIFY2(r.out.contains("progress of P001"), qPrintable(r.out));
    QFile f(pdf);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QVERIFY(f.readAll().startsWith("%PDF"));
    QStringList rows;
    for (const QString& l : Lines(csv)) {
      if (!l.startsWith('#') && !l.startsWith("session,")) rows << l;
    }
    QCOMPARE(rows.size(), ran);  // one row per session that ran, all of them P001's
    QVERIFY(Lines(csv).filter(QRegularExpression("^session,date,days,controller,status,protocol,"
                                                 "support_pct_100,support_pct_40,dtw_right_hip,"))
                .size() == 1);
    // without files: the table on stdout, one line per session
    const Result table = MustRun({"report", "progress", "--db", db_, "--patient", "P001"});
    QCOMPARE(table.code, 0);
    QCOMPARE(table.out.split('\n', Qt::SkipEmptyParts).size(), ran + 2);
  }

  void exportCsvAndJson() {
    const qint64 id = RunSession("admittance", "Test 1", 5);
    QVERIFY(id > 0);
    exo::Database db(db_.toStdString());
    const auto samples = exo::SampleRepository(db).ReadSamples(id);
    const QString rad = dir_.filePath("s.csv"), deg = dir_.filePath("s_deg.csv");
    QCOMPARE(MustRun({"export", "--db", db_, "--session", QString::number(id), "--format", "csv", "--out", rad}).code, 0);
    QCOMPARE(MustRun({"export", "--db", db_, "--session", QString::number(id), "--format", "csv", "--degrees",
                      "--out", deg}).code, 0);
    const QStringList a = Lines(rad), b = Lines(deg);
    QCOMPARE(a.size(), int(samples.size()) + 1);
    QCOMPARE(b.size(), int(samples.size()) + 1);
    const QStringList ha = a[0].split(','), hb = b[0].split(',');
    for (const char* col : {"time_s", "q_left_hip_rad", "q_ref_left_hip_rad", "command_right_knee_rad",
                            "zmp_x_m", "support_centre_y_m", "force_n", "force_z_n", "balanced", "zmp_inside"}) {
      QVERIFY2(ha.contains(col), col);
    }
    QVERIFY(hb.contains("q_left_hip_deg") && !hb.contains("q_left_hip_rad"));
    QVERIFY(hb.contains("force_n") && hb.contains("zmp_x_m"));  // only angles change unit
    const int qa = ha.indexOf("q_left_hip_rad"), qb = hb.indexOf("q_left_hip_deg");
    for (int row : {1, int(samples.size()) / 2, int(samples.size())}) {
      const double v_rad = a[row].split(',')[qa].toDouble(), v_deg = b[row].split(',')[qb].toDouble();
      QVERIFY(std::abs(v_rad - samples[row - 1].q[1]) < 1e-12);
      QVERIFY2(std::abs(v_deg - v_rad * 180 / std::numbers::pi) < 1e-9,
               qPrintable(QString("%1 vs %2").arg(v_deg).arg(v_rad)));
    }
    const QString stem = dir_.filePath("s");
    QVERIFY(Lines(stem + ".events.csv").size() >= 2);
    QVERIFY(Lines(stem + ".metrics.csv").size() > 20);
    QVERIFY(Lines(stem + ".params.csv").filter("controller,admittance").size() == 1);
    QVERIFY(Lines(dir_.filePath("s_deg.metrics.csv")).filter(",deg").size() > 0);

    const QString js = dir_.filePath("s.json");
    QCOMPARE(MustRun({"export", "--db", db_, "--session", QString::number(id), "--format", "json", "--out", js}).code, 0);
    QFile f(js);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QJsonObject j = QJsonDocument::fromJson(f.readAll()).object();
    QCOMPARE(j.value("sample_count").toInteger(), qint64(samples.size()));
    QCOMPARE(j.value("samples").toObject().value("force_n").toArray().size(), int(samples.size()));
    QCOMPARE(j.value("units").toObject().value("force_n").toString(), QString("N"));
    QCOMPARE(j.value("params").toObject().value("angle_unit").toObject().value("value").toString(), QString("rad"));
  }

  void errorsExitTwoAndWriteNothing_data() {
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QString>("mentions");
    const QString db = "@DB@", out = "@OUT@";
    QTest::newRow("missing db") << QStringList{"session", "list", "--db", "@MISSING@"} << "does not exist";
    QTest::newRow("no db option") << QStringList{"patient", "list"} << "--db";
    QTest::newRow("not a database") << QStringList{"session", "list", "--db", "@JUNK@"} << "junk.db";
    QTest::newRow("unknown patient") << QStringList{"session", "run", "--db", db, "--patient", "NOPE",
                                                    "--controller", "position", "--seconds", "1"}
                                     << "NOPE";
    QTest::newRow("unknown protocol") << QStringList{"session", "run", "--db", db, "--protocol", "Nope 9",
                                                     "--controller", "position", "--seconds", "1"}
                                      << "Nope 9";
    QTest::newRow("unknown controller") << QStringList{"session", "run", "--db", db, "--controller", "magic"}
                                        << "magic";
    QTest::newRow("seconds out of range") << QStringList{"session", "run", "--db", db, "--controller",
                                                         "position", "--seconds", "-1"}
                                          << "--seconds";
    QTest::newRow("bws out of range") << QStringList{"session", "run", "--db", db, "--controller",
                                                     "position", "--bws", "0.9"}
                                      << "--bws";
    QTest::newRow("seconds and cycles") << QStringList{"session", "run", "--db", db, "--controller",
                                                       "position", "--seconds", "1", "--cycles", "2"}
                                        << "--cycles";
    QTest::newRow("unknown session show") << QStringList{"session", "show", "--db", db, "--id", "9999"} << "9999";
    QTest::newRow("unknown session export") << QStringList{"export", "--db", db, "--session", "9999", "--format",
                                                           "csv", "--out", out}
                                            << "9999";
    QTest::newRow("bad export format") << QStringList{"export", "--db", db, "--session", "1", "--format", "xml",
                                                      "--out", out}
                                       << "xml";
    QTest::newRow("unknown session report") << QStringList{"report", "--db", db, "--sessions", "1,9999", "--pdf",
                                                           out, "--csv", out + ".csv"}
                                            << "9999";
    QTest::newRow("bad span") << QStringList{"report", "--db", db, "--sessions", "1", "--span", "3:1", "--csv", out}
                              << "--span";
    QTest::newRow("bad session list") << QStringList{"report", "--db", db, "--sessions", "1,x", "--csv", out}
                                      << "--sessions";
    QTest::newRow("frames in realtime") << QStringList{"session", "run", "--db", db, "--controller",
                                                       "position", "--seconds", "1", "--realtime",
                                                       "--frames", out}
                                        << "--frames";
    QTest::newRow("progress unknown patient") << QStringList{"report", "progress", "--db", db, "--patient",
                                                             "NOPE", "--pdf", out}
                                              << "NOPE";
    QTest::newRow("progress no patient") << QStringList{"report", "progress", "--db", db, "--csv", out}
                                         << "--patient";
    QTest::newRow("patient height") << QStringList{"patient", "add", "--db", db, "--code", "P9", "--name", "X",
                                                   "--birth-year", "1980", "--sex", "male", "--height-m", "5",
                                                   "--weight-kg", "70"}
                                    << "--height-m";
    QTest::newRow("patient sex") << QStringList{"patient", "add", "--db", db, "--code", "P9", "--name", "X",
                                                "--birth-year", "1980", "--sex", "robot", "--height-m", "1.7",
                                                "--weight-kg", "70"}
                                 << "robot";
    QTest::newRow("duplicate patient") << QStringList{"patient", "add", "--db", db, "--code", "p001", "--name",
                                                      "X", "--birth-year", "1980", "--sex", "male", "--height-m",
                                                      "1.7", "--weight-kg", "70"}
                                       << "p001";
    QTest::newRow("new db, bad patient") << QStringList{"patient", "add", "--db", "@MISSING@", "--code", "P9",
                                                        "--name", "X", "--birth-year", "1800", "--sex", "male",
                                                        "--height-m", "1.7", "--weight-kg", "70"}
                                         << "--birth-year";
    QTest::newRow("protocol file invalid") << QStringList{"protocol", "import", "--db", db, "--file", "@BADJSON@"}
                                           << "bad_protocol.json";
    QTest::newRow("protocol file missing") << QStringList{"protocol", "import", "--db", db, "--file", "/nonexistent.json"}
                                           << "/nonexistent.json";
  }
  void errorsExitTwoAndWriteNothing() {
    QFETCH(QStringList, args);
    QFETCH(QString, mentions);
    const QString missing = dir_.filePath("missing.db"), junk = dir_.filePath("junk.db");
    const QString out = dir_.filePath("never.out"), bad = dir_.filePath("bad_protocol.json");
    {
      QFile j(junk);
      QVERIFY(j.open(QIODevice::WriteOnly));
      j.write("this is not an SQLite database, just some text of sufficient length ......\n");
      QFile b(bad);
      QVERIFY(b.open(QIODevice::WriteOnly));
      b.write(R"({"name": "Bad", "events": [{"trigger": {"type": "time", "at_s": 1}, "segment": "left_arm",
                  "kind": "push", "magnitude_n": 10, "direction": [0, 0, -1]}]})");
    }
    const QByteArray junk_before = [&] {
      QFile j(junk);
      j.open(QIODevice::ReadOnly);
      return j.readAll();
    }();
    for (QString& a : args) {
      a.replace("@DB@", db_).replace("@MISSING@", missing).replace("@JUNK@", junk).replace("@OUT@", out);
      a.replace("@BADJSON@", bad);
    }
    const qint64 sessions = SessionCount();
    const Result r = Cli(args);
    QVERIFY2(r.code == 2, qPrintable(Describe(r)));
    QVERIFY2(r.err.contains(mentions), qPrintable(Describe(r)));
    QVERIFY(!QFile::exists(missing));
    QVERIFY(!QFile::exists(out) && !QFile::exists(out + ".csv") && !QFile::exists(out + ".part"));
    QCOMPARE(SessionCount(), sessions);
    QFile j(junk);
    QVERIFY(j.open(QIODevice::ReadOnly));
    QCOMPARE(j.readAll(), junk_before);
    QFile::remove(junk);
    exo::Database db(db_.toStdString());
    QCOMPARE(int(exo::SessionRepository(db).ListAll().size()), int(sessions));
  }
};

QTEST_GUILESS_MAIN(SessionCliTest)
#include "session_cli_test.moc"
