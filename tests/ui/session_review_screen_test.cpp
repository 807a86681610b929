// Session review of a stored session: the plots, the metrics table (as stored, angles in the
// unit of the Settings), the events list and timeline, and notes typed in and saved to the
// database.
#include <QChartView>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QTableWidget>
#include <QtTest>

#include "database/metric_repository.h"
#include "database/patient_repository.h"
#include "database/protocol_repository.h"
#include "database/sample_repository.h"
#include "database/session_repository.h"
#include "tests/ui/ui_fixture.h"
#include "ui/common/background_task.h"
#include "ui/review/session_review_screen.h"

using namespace exo;

namespace {

// 3 s with the compliance check's 40 N push at 2 s, kept running after a fall so that the
// recording covers the push
int64_t runPushedSession(ui::SessionLauncher& launcher, const Database& db) {
  ui::SessionRequest r;
  r.plan.patient_id = PatientRepository(db).List().front().id;
  r.plan.protocol_id = ProtocolRepository(db).FindByName("Compliance check")->id;
  r.plan.params.controller = "position";
  r.plan.params.duration_s = 3;
  r.plan.params.body_weight_support_pct = 30;
  r.realtime = false;
  r.stop_on_fall = false;
  r.who = "tester";
  const ui::SessionResult result = launcher.start(r)->finish();
  if (!result.error.empty()) qFatal("session not stored: %s", result.error.c_str());
  return result.session_id;
}

}  // namespace

class SessionReviewScreenTest : public QObject {
  Q_OBJECT
 private slots:
  void showsPlotsMetricsEventsAndSavesNotes() {
    test::UiFixture f(/*seed=*/true);
    const int64_t id = runPushedSession(*f.launcher, *f.db);
    const auto stored_metrics = MetricRepository(*f.db).Read(id);
    const auto stored_events = SampleRepository(*f.db).ReadEvents(id);
    QVERIFY(stored_metrics.size() > 5);
    bool pushed = false;
    for (const SessionEvent& e : stored_events) pushed |= e.type == EventType::kPerturbationStart;
    QVERIFY2(pushed, "the protocol's push is among the stored events");

    ui::TaskRunner tasks;
    f.context->tasks = &tasks;
    ui::SessionReviewScreen screen(*f.context);
    screen.resize(1200, 800);
    screen.show();
    QVERIFY(QTest::qWaitForWindowExposed(&screen));
    QSignalSpy shown(&screen, &ui::SessionReviewScreen::sessionShown);
    screen.openSession(id);
    QVERIFY(shown.wait(30000));
    QCOMPARE(screen.sessionId(), id);

    // four joints, the force and the ZMP margin
    QCOMPARE(screen.findChildren<QChartView*>().size(), 6);
    QCOMPARE(screen.metricRowCount(), static_cast<int>(stored_metrics.size()));
    auto* events = screen.findChild<QTableWidget*>(QStringLiteral("reviewEvents"));
    QVERIFY(events);
    QCOMPARE(events->rowCount(), static_cast<int>(stored_events.size()));
    QStringList listed;
    for (int row = 0; row < events->rowCount(); ++row) {
      listed << events->item(row, 0)->text() + QLatin1Char(' ') + events->item(row, 1)->text();
    }
    QVERIFY2(!listed.filter(QRegularExpression(QStringLiteral("^2\\.0\\d [Pp]erturbation"))).isEmpty(),
             qPrintable(listed.join(QStringLiteral("; "))));

    // a metric in radians is shown in the Settings' unit
    auto* metrics = screen.findChild<QTableWidget*>(QStringLiteral("reviewMetrics"));
    QVERIFY(metrics);
    auto units = [metrics] {
      QStringList u;
      for (int row = 0; row < metrics->rowCount(); ++row) u << metrics->item(row, 2)->text();
      return u;
    };
    QVERIFY(units().contains(QStringLiteral("°")));
    f.settings->setAngleUnit(ui::AngleUnit::kRadians);
    QVERIFY(units().contains(QStringLiteral("rad")));
    QVERIFY(!units().contains(QStringLiteral("°")));

    // notes typed into the review are stored with the session
    auto* notes = screen.findChild<QPlainTextEdit*>(QStringLiteral("reviewNotes"));
    notes->setFocus();
    QTest::keyClick(notes, Qt::Key_End, Qt::ControlModifier);
    QTest::keyClicks(notes, QStringLiteral(" Patient tired after the push."));
    QTest::mouseClick(screen.findChild<QPushButton*>(QStringLiteral("saveNotes")), Qt::LeftButton);
    const std::string saved = SessionRepository(*f.db).Get(id).notes;
    QVERIFY2(saved.find("Patient tired after the push.") != std::string::npos, saved.c_str());
  }
};

QTEST_MAIN(SessionReviewScreenTest)
#include "session_review_screen_test.moc"
