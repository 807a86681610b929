// The emergency stop: the big button (and Esc) stops a running realtime session within one
// control period — the control loop runs at most one more tick after the click (counted in
// ticks; the wall-clock latency is printed, not asserted) — and the session is stored as
// aborted with an emergency-stop event. Pause holds the loop; closing the window during a
// session asks first and then stops the session and stores it.
#include <QApplication>
#include <QMessageBox>
#include <QPushButton>
#include <QTimer>
#include <QtTest>
#include <chrono>
#include <memory>
#include <thread>

#include "database/patient_repository.h"
#include "database/sample_repository.h"
#include "database/session_repository.h"
#include "tests/ui/ui_fixture.h"
#include "ui/main_window.h"
#include "ui/session/live_session_screen.h"

using namespace exo;
using Clock = std::chrono::steady_clock;

namespace {

ui::SessionRequest realtimeSession(const Database& db) {
  ui::SessionRequest r;
  r.plan.patient_id = PatientRepository(db).List().front().id;
  r.plan.params.controller = "position";
  r.plan.params.duration_s = 20;
  r.plan.params.body_weight_support_pct = 30;
  r.realtime = true;
  r.stop_on_fall = false;  // the session must still run when the stop arrives
  r.who = "tester";
  return r;
}

struct StopTiming {
  uint64_t ticks_before = 0, ticks_after = 0;
  double latency_s = 0;
  SessionOutcome outcome = SessionOutcome::kRunning;
};

// waits for the loop to report its end without running the UI event loop (the loop is on its
// own thread; the UI is not needed for the stop to arrive); the 10 s are the limit of a hang
StopTiming waitForStop(ui::LiveSessionScreen& live, uint64_t ticks_before, Clock::time_point clicked) {
  StopTiming t;
  t.ticks_before = ticks_before;
  while (Clock::now() - clicked < std::chrono::seconds(10)) {
    const auto snap = live.currentSnapshot();
    if (snap && snap->outcome != SessionOutcome::kRunning) {
      t.latency_s = std::chrono::duration<double>(Clock::now() - clicked).count();
      t.ticks_after = snap->ticks;
      t.outcome = snap->outcome;
      return t;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  t.latency_s = 1e9;
  return t;
}

bool waitRunning(ui::LiveSessionScreen& live, uint64_t ticks) {
  for (int i = 0; i < 500; ++i) {
    QTest::qWait(10);
    auto s = live.currentSnapshot();
    if (s && s->ticks >= ticks) return true;
  }
  // what the loop did instead
  if (auto s = live.currentSnapshot()) {
    qWarning("after 5 s: %llu ticks, outcome %d, session time %.3f s, running %d",
             static_cast<unsigned long long>(s->ticks), static_cast<int>(s->outcome), s->sample.time_s,
             live.isRunning());
  } else {
    qWarning("after 5 s: no session attached");
  }
  return false;
}

}  // namespace

class EmergencyStopTest : public QObject {
  Q_OBJECT
 private slots:
  void buttonStopsTheLoopWithinOneControlPeriod() {
    test::UiFixture f(/*seed=*/true);
    ui::MainWindow window(*f.context);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    window.showScreen(ui::MainWindow::Screen::kPatients);  // the button is visible on every screen
    window.startSession(realtimeSession(*f.db));
    ui::LiveSessionScreen& live = *window.live();
    QVERIFY(waitRunning(live, 15));
    QPushButton* estop = window.emergencyStopButton();
    QVERIFY(estop->isVisible());
    QVERIFY(estop->text().contains(QStringLiteral("Esc")));

    const uint64_t before = live.currentSnapshot()->ticks;
    const auto clicked = Clock::now();
    QTest::mouseClick(estop, Qt::LeftButton);
    const StopTiming t = waitForStop(live, before, clicked);
    const double period = 0.02;
    qInfo("e-stop: %llu tick(s) after the click, loop ended %.1f ms after it (period %.0f ms)",
          static_cast<unsigned long long>(t.ticks_after - t.ticks_before), t.latency_s * 1000, period * 1000);
    QCOMPARE(t.outcome, SessionOutcome::kEmergencyStopped);
    // the command is drained at the start of the next tick: at most one tick ran after the click
    QVERIFY2(t.ticks_after - t.ticks_before <= 1, "the loop ran more than one tick after the e-stop");

    QSignalSpy stored(&live, &ui::LiveSessionScreen::sessionStored);
    QVERIFY(stored.wait(30000));
    const auto result = stored.takeFirst().at(0).value<ui::SessionResult>();
    QCOMPARE(SessionRepository(*f.db).Get(result.session_id).status, SessionStatus::kAborted);
    bool event = false;
    for (const SessionEvent& e : SampleRepository(*f.db).ReadEvents(result.session_id)) {
      event |= e.type == EventType::kEmergencyStop;
    }
    QVERIFY2(event, "the emergency stop is in the session's events");
  }

  void escapeKeyStopsTheSessionFromAnyScreen() {
    test::UiFixture f(/*seed=*/true);
    ui::MainWindow window(*f.context);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    window.startSession(realtimeSession(*f.db));
    window.showScreen(ui::MainWindow::Screen::kProtocols);
    ui::LiveSessionScreen& live = *window.live();
    QVERIFY(waitRunning(live, 10));
    const uint64_t before = live.currentSnapshot()->ticks;
    const auto pressed = Clock::now();
    QTest::keyClick(&window, Qt::Key_Escape);
    const StopTiming t = waitForStop(live, before, pressed);
    QCOMPARE(t.outcome, SessionOutcome::kEmergencyStopped);
    QVERIFY(t.ticks_after - t.ticks_before <= 1);
    QCOMPARE(window.currentScreen(), ui::MainWindow::Screen::kLive);  // shows what happened
    QSignalSpy stored(&live, &ui::LiveSessionScreen::sessionStored);
    QVERIFY(stored.wait(30000));
  }

  void closingTheWindowDuringASessionAsksThenEndsItSafely() {
    test::UiFixture f(/*seed=*/true);
    ui::MainWindow window(*f.context);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    window.startSession(realtimeSession(*f.db));
    ui::LiveSessionScreen& live = *window.live();
    QVERIFY(waitRunning(live, 5));
    const int64_t id = SessionRepository(*f.db).ListAll().back().id;
    // answers the question the window asks with `button` (polls until the box is up; after 5 s
    // without one it gives up, so that a missing question fails the test instead of hanging it)
    auto answer = [](QMessageBox::StandardButton button, bool* asked) {
      auto* poll = new QTimer;
      auto waited = std::make_shared<int>(0);
      QObject::connect(poll, &QTimer::timeout, poll, [poll, button, asked, waited] {
        auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
        if (box && box->button(button)) {
          *asked = true;
          box->button(button)->click();
        } else if ((*waited += 20) < 5000) {
          return;
        }
        poll->deleteLater();
        poll->stop();
      });
      poll->start(20);
    };
    bool asked = false;
    answer(QMessageBox::No, &asked);
    QVERIFY(!window.close());  // "No": the window stays and the session goes on
    QVERIFY(asked);
    QVERIFY(live.isRunning());
    asked = false;
    answer(QMessageBox::Yes, &asked);
    QVERIFY(window.close());
    QVERIFY(asked);
    QVERIFY(!live.hasSession());  // stopped and stored before the window went
    const SessionRecord record = SessionRepository(*f.db).Get(id);
    QCOMPARE(record.status, SessionStatus::kAborted);
    bool stopped = false;
    for (const SessionEvent& e : SampleRepository(*f.db).ReadEvents(id)) stopped |= e.type == EventType::kStop;
    QVERIFY2(stopped, "ended by an operator stop, not left running");
    QVERIFY(SampleRepository(*f.db).CountSamples(id) > 0);
  }

  void pauseHoldsAndResumes() {
    test::UiFixture f(/*seed=*/true);
    ui::MainWindow window(*f.context);
    window.show();
    window.startSession(realtimeSession(*f.db));
    ui::LiveSessionScreen& live = *window.live();
    QVERIFY(waitRunning(live, 10));
    QTest::keyClick(&window, Qt::Key_F8);
    QTRY_VERIFY_WITH_TIMEOUT(live.currentSnapshot()->paused, 2000);
    QTest::keyClick(&window, Qt::Key_F8);
    QTRY_VERIFY_WITH_TIMEOUT(!live.currentSnapshot()->paused, 2000);
    QVERIFY(live.isRunning());
    QSignalSpy stored(&live, &ui::LiveSessionScreen::sessionStored);
    live.stop();
    QVERIFY(stored.wait(30000));
    QCOMPARE(stored.takeFirst().at(0).value<ui::SessionResult>().outcome, SessionOutcome::kStopped);
  }
};

QTEST_MAIN(EmergencyStopTest)
#include "emergency_stop_test.moc"
