// The live session screen while a realtime simulated session runs: the OSMesa view draws the
// model, the four joint charts carry measured and reference curves, the force chart the
// session's own safety threshold, the elapsed time and gait cycles count, the balance lamp says
// something, and the Stop button ends the session normally. (Its frame rate is a figure,
// measured by `exobalance --measure-live` / scripts/measure_gui.sh, not asserted here.)
#include <QChartView>
#include <QLabel>
#include <QLineSeries>
#include <QPushButton>
#include <QSet>
#include <QtTest>

#include <limits>

#include "database/patient_repository.h"
#include "tests/ui/ui_fixture.h"
#include "tests/ui/widget_input.h"
#include "ui/main_window.h"
#include "ui/session/live_session_screen.h"

using namespace exo;
using test::child;

namespace {

// distinct colours in a sparse grid of the image: a drawn scene has many, a blank frame one
int distinctColours(const QImage& image) {
  QSet<QRgb> colours;
  for (int y = 0; y < image.height(); y += 8) {
    for (int x = 0; x < image.width(); x += 8) colours.insert(image.pixel(x, y));
  }
  return colours.size();
}

}  // namespace

class LiveSessionScreenTest : public QObject {
  Q_OBJECT
 private slots:
  void showsTheSessionLiveAndStops() {
    test::UiFixture f(/*seed=*/true);
    ui::MainWindow window(*f.context);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    ui::SessionRequest r;
    r.plan.patient_id = PatientRepository(*f.db).List().front().id;
    r.plan.params.controller = "position";
    r.plan.params.duration_s = 20;
    r.plan.params.body_weight_support_pct = 30;
    r.plan.params.safety_threshold_n = 150;
    r.realtime = true;
    r.stop_on_fall = false;
    r.who = "tester";
    window.startSession(r);
    QCOMPARE(window.currentScreen(), ui::MainWindow::Screen::kLive);
    ui::LiveSessionScreen& live = *window.live();
    // a second of the session on the wall clock
    QTRY_VERIFY_WITH_TIMEOUT(live.currentSnapshot() && live.currentSnapshot()->sample.time_s >= 1.0, 10000);
    QTest::qWait(200);  // a few timer updates after it

    QVERIFY2(live.viewStats().frames_shown >= 3, "the live view showed no frames");
    const QImage frame = live.currentFrame();
    QVERIFY(!frame.isNull());
    QVERIFY2(distinctColours(frame) > 20, "the frame is blank");

    const QList<QChartView*> charts = live.findChildren<QChartView*>();
    QCOMPARE(charts.size(), 5);
    int joint_charts = 0;
    for (QChartView* view : charts) {
      const auto series = view->chart()->series();
      QCOMPARE(series.size(), 2);
      auto* a = qobject_cast<QLineSeries*>(series[0]);
      auto* b = qobject_cast<QLineSeries*>(series[1]);
      QVERIFY(a && b);
      if (view->chart()->title().contains(QStringLiteral("force"))) {
        // the threshold line is the session's, not the default 180 N
        QLineSeries* threshold = a->name().contains(QStringLiteral("threshold")) ? a : b;
        QVERIFY(threshold->count() >= 2);
        QCOMPARE(threshold->at(0).y(), 150.0);
      } else {
        ++joint_charts;
        QVERIFY2(a->count() > 10 && b->count() > 10, qPrintable(view->chart()->title()));
      }
    }
    QCOMPARE(joint_charts, 4);

    const QString elapsed = child<QLabel>(live, "elapsedLabel")->text();
    QVERIFY2(elapsed.endsWith(QStringLiteral("/ 20.0 s")) && !elapsed.startsWith(QStringLiteral("0.0")),
             qPrintable(elapsed));
    QVERIFY(child<QLabel>(live, "cyclesLabel")->text().startsWith(QStringLiteral("gait cycles")));
    QVERIFY(child<QLabel>(live, "balanceLamp")->text() != QStringLiteral("Balance: –"));
    QVERIFY(child<QPushButton>(live, "pauseButton")->text().contains(QStringLiteral("F8")));
    // the time above the session's own threshold (no strap force acts in this session)
    const QString perturbation = child<QLabel>(live, "perturbationLamp")->text();
    QVERIFY2(perturbation.endsWith(QStringLiteral("0.0 s above 150 N")), qPrintable(perturbation));

    QSignalSpy stored(&live, &ui::LiveSessionScreen::sessionStored);
    QTest::mouseClick(child<QPushButton>(live, "stopButton"), Qt::LeftButton);
    QVERIFY(stored.wait(30000));
    QCOMPARE(stored.takeFirst().at(0).value<ui::SessionResult>().outcome, SessionOutcome::kStopped);
    QVERIFY(child<QLabel>(live, "liveBanner")->text().contains(QStringLiteral("stopped by the operator")));
  }

  // b is one-step capturability, told by the XCoM margin; a step's flight phase has no support
  // polygon (the lamp once said "inf cm outside" there)
  void balanceLampNamesEachState() {
    Sample s;
    s.support_points = 4;
    s.xcom_margin_m = 0.023;
    s.flags = kSampleBalanced;
    QCOMPARE(ui::LiveSessionScreen::balanceText(s),
             QStringLiteral("Balanced: XCoM inside the support polygon (margin 2.3 cm)"));
    s.xcom_margin_m = -0.305;
    QCOMPARE(ui::LiveSessionScreen::balanceText(s),
             QStringLiteral("Balanced: one step catches the XCoM, 30.5 cm outside the support polygon"));
    s.xcom_margin_m = -0.617;
    s.flags = 0;
    QCOMPARE(ui::LiveSessionScreen::balanceText(s),
             QStringLiteral("OUT OF BALANCE: XCoM 61.7 cm outside the support polygon, beyond one step"));
    s.support_points = 0;
    s.xcom_margin_m = -std::numeric_limits<double>::infinity();
    QCOMPARE(ui::LiveSessionScreen::balanceText(s), QStringLiteral("OUT OF BALANCE: no foot carries load"));
    s.flags = kSampleFallen;
    QCOMPARE(ui::LiveSessionScreen::balanceText(s), QStringLiteral("FALL DETECTED"));
  }
};

QTEST_MAIN(LiveSessionScreenTest)
#include "live_session_screen_test.moc"
