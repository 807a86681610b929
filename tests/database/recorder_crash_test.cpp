// A session whose process is killed (SIGKILL) mid-run: at most the last second of samples is
// lost, and the next open marks the session 'interrupted'. While the recorder lives, other
// connections leave its 'running' session alone.

#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>
#include <algorithm>
#include <chrono>
#include <string>
#include <thread>

#include "database/audit_log.h"
#include "database/database.h"
#include "database/sample_repository.h"
#include "database/session_repository.h"
#include "tests/database/test_support.h"

#ifndef EXO_DB_RECORD_HELPER
#error "EXO_DB_RECORD_HELPER must name the record helper executable"
#endif

using namespace exo;
using namespace std::chrono_literals;

namespace {

double EpochSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

class RecorderCrashTest : public QObject {
  Q_OBJECT

 private slots:
  void killedRecorderLosesAtMostOneSecond() {
    QTemporaryDir dir;
    const std::string path = exo::test::DbPath(dir);
    int64_t session = 0;
    {
      Database db(path);
      SessionPlan plan;
      plan.params = exo::test::MakeParams();
      session = SessionRepository(db).CreatePlanned(plan, "alice");
    }

    QProcess child;
    child.setProcessChannelMode(QProcess::ForwardedErrorChannel);
    child.start(QStringLiteral(EXO_DB_RECORD_HELPER),
                {QString::fromStdString(path), QString::number(session)});
    QVERIFY2(child.waitForStarted(5000), qPrintable(child.errorString()));
    QVERIFY(child.waitForReadyRead(10000));
    QCOMPARE(child.readLine().trimmed(), QByteArray("recording"));

    std::this_thread::sleep_for(1500ms);
    {
      // a live recorder in another process: opening must not mark its session interrupted
      Database db(path);
      QVERIFY(db.interrupted_at_open().empty());
      QCOMPARE(SessionRepository(db).Get(session).status, SessionStatus::kRunning);
      QVERIFY(SampleRepository(db).CountSamples(session) > 0);  // committed while running
    }
    std::this_thread::sleep_for(500ms);

    const double killed_at = EpochSeconds();
    child.kill();  // SIGKILL: no destructor, no Finish, no last commit
    QVERIFY(child.waitForFinished(5000));
    QCOMPARE(child.exitStatus(), QProcess::CrashExit);

    Database db(path);
    QCOMPARE(db.interrupted_at_open(), std::vector<int64_t>{session});
    const SessionRecord r = SessionRepository(db).Get(session);
    QCOMPARE(r.status, SessionStatus::kInterrupted);
    QCOMPARE(r.run_by, std::string("record_helper"));

    SampleRepository samples(db);
    const std::vector<Sample> stored = samples.ReadSamples(session);
    QVERIFY2(stored.size() > 200, std::to_string(stored.size()).c_str());  // ~2 s at 200 Hz
    const double last = stored.back().time_s;
    qInfo("last stored sample %.3f s before the kill, %zu samples", killed_at - last,
          stored.size());
    QVERIFY2(last >= killed_at - 1.0, std::to_string(killed_at - last).c_str());
    QVERIFY(last <= killed_at);
    // nothing in between was lost: ticks 0..n-1 without a gap, times increasing
    const std::vector<int64_t> ticks = samples.ReadTicks(session);
    QCOMPARE(ticks.front(), int64_t{0});
    QCOMPARE(ticks.back(), int64_t(ticks.size()) - 1);
    QVERIFY(std::is_sorted(stored.begin(), stored.end(),
                           [](const Sample& a, const Sample& b) { return a.time_s < b.time_s; }));
    QVERIFY(!samples.ReadEvents(session).empty());

    const std::vector<AuditEntry> audit = AuditLog(db).List("sessions", session);
    QVERIFY2(QString::fromStdString(audit.back().change).contains("running -> interrupted"),
             audit.back().change.c_str());
    // the record is consistent after the crash
    QCOMPARE(exo::test::QueryText(db, "PRAGMA integrity_check"), std::string("ok"));
  }
};

QTEST_GUILESS_MAIN(RecorderCrashTest)
#include "recorder_crash_test.moc"
