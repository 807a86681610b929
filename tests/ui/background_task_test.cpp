// Long work off the UI thread: a batch of simulated trials runs in the background with a
// progress bar in the main window, the UI keeps handling events meanwhile, and the Cancel
// button stops the batch (the trial in progress is stored as stopped, the rest are skipped).
// A job that throws reaches its caller as a message, not as a crash.
#include <QDeadlineTimer>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QtTest>
#include <stdexcept>

#include "database/patient_repository.h"
#include "database/session_repository.h"
#include "tests/ui/ui_fixture.h"
#include "ui/common/background_task.h"
#include "ui/main_window.h"
#include "ui/trial/trial_report_screen.h"

using namespace exo;

class BackgroundTaskTest : public QObject {
  Q_OBJECT
 private slots:
  void batchOfTrialsShowsProgressKeepsTheUiAliveAndCancels() {
    test::UiFixture f(/*seed=*/true);
    ui::MainWindow window(*f.context);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    ui::TrialPlan plan;
    plan.base.plan.patient_id = PatientRepository(*f.db).List().front().id;
    plan.base.plan.params.duration_s = 30;  // long trials: the cancel arrives during the first
    plan.base.stop_on_fall = false;
    plan.base.who = "tester";
    plan.controllers = {"position", "position"};
    plan.trials = 3;
    const std::size_t before = SessionRepository(*f.db).ListAll().size();

    ui::TaskRunner& tasks = *window.tasks();
    auto* bar = tasks.findChild<QProgressBar*>();
    auto* cancel = tasks.findChild<QPushButton*>(QStringLiteral("cancelTask"));
    QSignalSpy finished(&tasks, &ui::TaskRunner::jobFinished);
    window.trialReport()->runBatch(plan);
    QCOMPARE(tasks.activeCount(), 1);
    QVERIFY(tasks.isVisible() && bar->isVisible() && cancel->isVisible());

    // the UI thread keeps running its event loop while the batch runs: the bar, set through
    // queued signals from the worker, takes new values between turns of this thread's loop
    // (counted, not timed; the 20 s are only the limit of a hang)
    QDeadlineTimer hang(20000);
    int last_value = 0, progressed = 0;
    while (!hang.hasExpired() && progressed < 3) {
      QTest::qWait(20);
      if (bar->value() > last_value) ++progressed;  // the bar moves with the simulated time
      last_value = std::max(last_value, bar->value());
    }
    QVERIFY2(progressed >= 3, "the progress bar did not move while the batch ran");
    QCOMPARE(tasks.activeCount(), 1);

    QTest::mouseClick(cancel, Qt::LeftButton);
    QVERIFY(finished.wait(30000));
    QCOMPARE(tasks.activeCount(), 0);
    QTRY_VERIFY(!tasks.isVisible());
    const auto sessions = SessionRepository(*f.db).ListAll();
    QVERIFY2(sessions.size() - before < 6, "the batch ran to its end despite the cancel");
    QVERIFY(sessions.size() > before);  // what ran is kept
    QCOMPARE(sessions.back().status, SessionStatus::kAborted);  // the trial in progress: stopped
    const QString status = window.trialReport()->findChild<QLabel*>(QStringLiteral("trialStatus"))->text();
    QVERIFY2(status.contains(QStringLiteral("cancelled")), qPrintable(status));
  }

  void failingJobReportsItsMessage() {
    ui::TaskRunner tasks;
    ui::TaskOutcome seen;
    bool done = false;
    tasks.run(QStringLiteral("Exporting the report"),
              [](ui::TaskControl&) { throw std::runtime_error("disk full"); },
              [&](const ui::TaskOutcome& o) {
                seen = o;
                done = true;
              });
    QTRY_VERIFY_WITH_TIMEOUT(done, 10000);
    QVERIFY(!seen.ok);
    QVERIFY2(seen.error.contains(QStringLiteral("Exporting the report")) && seen.error.contains(QStringLiteral("disk full")),
             qPrintable(seen.error));
  }
};

QTEST_MAIN(BackgroundTaskTest)
#include "background_task_test.moc"
