// Sessions on hardware as a user runs them: exobalance-drive-sim (the four CiA 402 drives and
// the sensor nodes, backed by MuJoCo) as a separate process on a virtualcan bus of its own
// port, exobalance-cli session run --backend can against it; the session is stored in a real
// SQLite database and reported like a simulated one. Injected faults end the session with a
// quick stop and their events; a master that dies leaves the drives in the 0x6007 reaction.
// What happens is asserted, not how fast (the session's time is the bus's wall clock): the bus
// rate and the reaction times are figures of bench/hw/can_cycle_bench; a wait's limit here
// only ends a hang.

#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QtTest>

#include "tests/app/cli_process.h"

#include "tests/core/hw/virtual_can.h"

namespace {

using Result = exo::test::CliResult;
using exo::test::Cli;
using exo::test::Describe;

QString ScratchTemplate() { return exo::test::ScratchTemplate(QStringLiteral("can-session-test")); }

// exobalance-drive-sim on its own port; collects its stdout
class DriveSim {
 public:
  explicit DriveSim(const QStringList& extra = {}) {
    interface_ =
        QString::fromStdString(exo::hw::test::VirtualCanInterface(exo::hw::test::FreeLocalPort()));
    process_.setProcessChannelMode(QProcess::SeparateChannels);
    process_.start(QStringLiteral(EXO_DRIVE_SIM),
                   QStringList{"--can-plugin", "virtualcan", "--can-interface", interface_,
                               "--seconds", "120"} +
                       extra);
  }
  ~DriveSim() {
    if (process_.state() != QProcess::NotRunning) {
      process_.terminate();
      if (!process_.waitForFinished(5000)) {
        process_.kill();
        process_.waitForFinished();
      }
    }
  }
  // waits until stdout holds `text`
  bool WaitFor(const QString& text, int timeout_ms) {
    QElapsedTimer t;
    t.start();
    while (!out_.contains(text)) {
      if (t.elapsed() > timeout_ms || process_.state() == QProcess::NotRunning) {
        out_ += QString::fromUtf8(process_.readAllStandardOutput());
        return out_.contains(text);
      }
      process_.waitForReadyRead(50);
      out_ += QString::fromUtf8(process_.readAllStandardOutput());
    }
    return true;
  }
  int Count(const QString& text) {
    out_ += QString::fromUtf8(process_.readAllStandardOutput());
    return out_.count(text);
  }
  QString Output() {
    out_ += QString::fromUtf8(process_.readAllStandardOutput());
    return out_ + "\nstderr: " + QString::fromUtf8(process_.readAllStandardError());
  }
  const QString& interface() const { return interface_; }

 private:
  QProcess process_;
  QString interface_;
  QString out_;
};

QJsonObject Json(const Result& r) {
  const QStringList lines = r.out.trimmed().split('\n');
  return QJsonDocument::fromJson(lines.isEmpty() ? QByteArray() : lines.last().toUtf8()).object();
}

bool HasEvent(const QJsonArray& events, const QString& type, const QString& text) {
  for (const QJsonValue& v : events) {
    const QJsonObject e = v.toObject();
    if (e["type"].toString() == type && e["message"].toString().contains(text)) return true;
  }
  return false;
}

}  // namespace

class CanSessionTest : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_{ScratchTemplate()};
  QString db_;

 private slots:
  void initTestCase() {
    QVERIFY2(QFile::exists(QStringLiteral(EXO_CLI)), EXO_CLI);
    QVERIFY2(QFile::exists(QStringLiteral(EXO_DRIVE_SIM)), EXO_DRIVE_SIM);
    QVERIFY(tmp_.isValid());
    db_ = tmp_.filePath("clinic.db");
    const Result r =
        Cli({"patient", "add", "--db", db_, "--code", "P-CAN", "--name", "Bus Test", "--birth-year",
             "1970", "--sex", "female", "--height-m", "1.70", "--weight-kg", "68"});
    QVERIFY2(r.code == 0, qPrintable(Describe(r)));
  }

  void usageErrorsOfTheCanBackend() {
    Result r = Cli({"session", "run", "--db", db_, "--controller", "position", "--backend", "sim",
                    "--can-plugin", "virtualcan"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("need --backend can"), qPrintable(Describe(r)));
    r = Cli({"session", "run", "--db", db_, "--controller", "position", "--backend", "can",
             "--hw-config", "/nonexistent/hw.json"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("/nonexistent/hw.json"), qPrintable(Describe(r)));
    r = Cli({"session", "run", "--db", db_, "--controller", "position", "--backend", "fpga"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("known: sim, can"), qPrintable(Describe(r)));
  }

  void wholeSessionOverCanIsRecordedAndReported() {
    DriveSim sim;
    QVERIFY2(sim.WaitFor("ready:", 60000), qPrintable(sim.Output()));
    // the shipped bus (20 ms SYNC) with the controller at its own 50 Hz; what the 2 ms bus
    // reaches is can_cycle_bench's figure (a loaded machine starves it into a bus fault)
    const QString config = QStringLiteral(EXO_RESOURCE_DIR) + "/hw/exo_drives.json";
    const Result run =
        Cli({"session", "run", "--db", db_, "--patient", "P-CAN", "--controller", "position",
             "--seconds", "3", "--backend", "can", "--can-plugin", "virtualcan", "--can-interface",
             sim.interface(), "--hw-config", config, "--json"});
    QVERIFY2(run.code == 0, qPrintable(Describe(run) + "\ndrive sim:\n" + sim.Output()));
    qInfo("%s", qPrintable(run.err.trimmed()));
    const QJsonObject j = Json(run);
    QCOMPARE(j["status"].toString(), QString("completed"));
    QCOMPARE(j["outcome"].toString(), QString("completed"));
    // 3 s at 50 Hz: one tick a deadline at most (a loaded machine may skip late ones)
    const int samples = j["samples_written"].toInt();
    QVERIFY2(samples > 0 && samples <= 151, qPrintable(QString::number(samples)));
    QCOMPARE(j["dropped_samples"].toInt(), 0);
    const QJsonObject metrics = j["metrics"].toObject();
    QVERIFY(metrics.contains("tracking_error_right_hip"));
    // the drives follow: position control over the bus tracks within the drives' lag (drives
    // that stood still at their start pose would be ~0.4 rad off the reference)
    QVERIFY2(metrics["tracking_error_right_knee"].toObject()["value"].toDouble() < 0.25,
             qPrintable(QJsonDocument(metrics).toJson()));
    const QRegularExpressionMatch sync = QRegularExpression("SYNC ([0-9.]+) Hz").match(run.err);
    QVERIFY2(sync.hasMatch() && sync.captured(1).toDouble() > 0, qPrintable(run.err));
    QVERIFY(sim.WaitFor("model reset at phase", 10000));

    const int id = j["session_id"].toInt();
    const Result show =
        Cli({"session", "show", "--db", db_, "--id", QString::number(id), "--json"});
    QVERIFY2(show.code == 0, qPrintable(Describe(show)));
    const QJsonObject s = Json(show);
    QCOMPARE(s["samples"].toInt(), samples);
    const QJsonArray events = s["events"].toArray();
    QVERIFY2(HasEvent(events, "info", "all drives in Operation enabled"),
             qPrintable(QJsonDocument(events).toJson()));
    QVERIFY(HasEvent(events, "info", "ExoBalance sim drive right_hip"));
    QVERIFY(HasEvent(events, "info", "run settings: backend can"));
    const QString text = QString::fromUtf8(QJsonDocument(s).toJson());
    QVERIFY2(text.contains("hardware"), qPrintable(text.left(2000)));  // the session's mode
    // reported like a simulated session: the same metrics
    const Result sim_run = Cli({"session", "run", "--db", db_, "--patient", "P-CAN", "--controller",
                                "position", "--seconds", "1", "--json"});
    QVERIFY2(sim_run.code == 0, qPrintable(Describe(sim_run)));
    QCOMPARE(Json(sim_run)["metrics"].toObject().keys(), metrics.keys());
    const Result list = Cli({"session", "list", "--db", db_, "--patient", "P-CAN"});
    QVERIFY2(list.code == 0 && list.out.contains(QString::number(id)), qPrintable(Describe(list)));
    const Result human = Cli({"session", "show", "--db", db_, "--id", QString::number(id)});
    QVERIFY2(human.out.contains(QString("%1 samples").arg(samples)), qPrintable(Describe(human)));
    QVERIFY(human.out.contains("tracking_error_right_hip"));
  }

  void injectedFaultStopsTheSession_data() {
    QTest::addColumn<QString>("fault");
    QTest::addColumn<QString>("safety");
    QTest::addColumn<QString>("detail");
    QTest::newRow("heartbeat-loss") << "heartbeat-loss"
                                    << "heartbeat lost"
                                    << "right_knee (node 3) heartbeat lost";
    QTest::newRow("emcy") << "emcy"
                          << "emergency (EMCY)"
                          << "EMCY 0x2310";
  }

  void injectedFaultStopsTheSession() {
    QFETCH(QString, fault);
    QFETCH(QString, safety);
    QFETCH(QString, detail);
    DriveSim sim({"--fault", fault, "--fault-at", "1.0"});
    QVERIFY2(sim.WaitFor("ready:", 60000), qPrintable(sim.Output()));
    const Result run = Cli({"session", "run", "--db", db_, "--controller", "position", "--seconds",
                            "8", "--backend", "can", "--can-plugin", "virtualcan",
                            "--can-interface", sim.interface(), "--json"});
    QVERIFY2(run.code == 0, qPrintable(Describe(run) + "\n" + sim.Output()));
    const QJsonObject j = Json(run);
    QCOMPARE(j["outcome"].toString(), QString("fault"));
    QCOMPARE(j["status"].toString(), QString("aborted"));
    QVERIFY(j["seconds"].toDouble() < 8);  // ended by the fault, before its planned end
    const Result show = Cli({"session", "show", "--db", db_, "--id",
                             QString::number(j["session_id"].toInt()), "--json"});
    const QJsonArray events = Json(show)["events"].toArray();
    const QString dump = QString::fromUtf8(QJsonDocument(events).toJson());
    QVERIFY2(HasEvent(events, "safety_reaction", safety), qPrintable(dump));
    QVERIFY2(HasEvent(events, "fault", detail), qPrintable(dump));
    QVERIFY2(HasEvent(events, "safety_reaction", "quick stop of all drives"), qPrintable(dump));
    // the simulator shows the drives that hear the master in Quick stop active
    QVERIFY2(sim.WaitFor("Quick stop active", 10000), qPrintable(sim.Output()));
  }

  void lostMasterLeavesTheDrivesInQuickStop() {
    DriveSim sim;
    QVERIFY2(sim.WaitFor("ready:", 60000), qPrintable(sim.Output()));
    QProcess cli;
    cli.start(QStringLiteral(EXO_CLI), {"session", "run", "--db", db_, "--controller", "position",
                                        "--seconds", "30", "--backend", "can", "--can-plugin",
                                        "virtualcan", "--can-interface", sim.interface()});
    QVERIFY(cli.waitForStarted(10000));
    QVERIFY2(sim.WaitFor("model reset at phase", 30000), qPrintable(sim.Output()));
    QTest::qWait(1000);  // walking under the master's set-points
    cli.kill();          // the master's process dies: no heartbeat, no SYNC, no set-point
    cli.waitForFinished(5000);
    QElapsedTimer t;
    t.start();
    QVERIFY2(sim.WaitFor("abort connection 0x6007", 10000), qPrintable(sim.Output()));
    QTRY_VERIFY2_WITH_TIMEOUT(sim.Count("Quick stop active") >= 4, qPrintable(sim.Output()), 10000);
    qInfo("all four drives in the abort-connection quick stop %lld ms after the master was killed",
          static_cast<long long>(t.elapsed()));
    // the killed run left its session "running": the run lock marks it as not ended
  }
};

QTEST_GUILESS_MAIN(CanSessionTest)
#include "can_session_test.moc"
