// A short simulated session started from the New session screen runs live, completes, is
// stored with its metrics and appears in the patient's history.
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRadioButton>
#include <QScrollArea>
#include <QTableView>
#include <QtTest>

#include "database/metric_repository.h"
#include "database/patient_repository.h"
#include "database/sample_repository.h"
#include "database/session_repository.h"
#include "tests/ui/ui_fixture.h"
#include "tests/ui/widget_input.h"
#include "ui/common/background_task.h"
#include "ui/main_window.h"
#include "ui/patients/patients_screen.h"
#include "ui/patients/session_history_model.h"
#include "ui/session/live_session_screen.h"
#include "ui/session/new_session_screen.h"

using namespace exo;
using test::child;
using test::retype;
using test::clickLabel;

class NewSessionFlowTest : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { test::useCLocale(); }

  void shortSimulatedSessionCompletesAndIsInTheHistory() {
    test::UiFixture f(/*seed=*/true);
    ui::MainWindow window(*f.context);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    const Patient demo = PatientRepository(*f.db).List().front();

    window.showScreen(ui::MainWindow::Screen::kNewSession);
    ui::NewSessionScreen& screen = *window.newSession();
    auto* patient = child<QComboBox>(screen, "sessionPatient");
    patient->setCurrentIndex(patient->findData(QVariant::fromValue<qint64>(demo.id)));
    auto* controller = child<QComboBox>(screen, "sessionController");
    controller->setCurrentIndex(controller->findData(QStringLiteral("position")));
    clickLabel(child<QRadioButton>(screen, "lengthByDuration"));
    retype(child<QDoubleSpinBox>(screen, "sessionDuration"), QStringLiteral("0.6"));
    retype(child<QDoubleSpinBox>(screen, "sessionSupport"), QStringLiteral("30"));
    QSignalSpy stored(window.live(), &ui::LiveSessionScreen::sessionStored);
    QTest::mouseClick(child<QPushButton>(screen, "startSession"), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(!screen.isStarting(), 30000);  // started in the background
    QVERIFY2(window.live()->hasSession(),
             qPrintable(child<QLabel>(screen, "newSessionMessage")->text()));
    QCOMPARE(window.currentScreen(), ui::MainWindow::Screen::kLive);
    QVERIFY(stored.wait(60000));

    const auto result = stored.takeFirst().at(0).value<ui::SessionResult>();
    QVERIFY2(result.error.empty(), result.error.c_str());
    QCOMPARE(result.outcome, SessionOutcome::kCompleted);
    const SessionRecord record = SessionRepository(*f.db).Get(result.session_id);
    QCOMPARE(record.status, SessionStatus::kCompleted);
    QVERIFY(record.patient_id && *record.patient_id == demo.id);
    QCOMPARE(record.params.body_weight_support_pct, 30.0);
    QVERIFY(record.params.duration_s && *record.params.duration_s == 0.6);
    // 0.6 s at 50 Hz: 30 ticks recorded
    QCOMPARE(SampleRepository(*f.db).CountSamples(result.session_id), int64_t{30});
    const auto metrics = MetricRepository(*f.db).Read(result.session_id);
    QVERIFY(!metrics.empty());
    bool duration_found = false;
    for (const MetricValue& m : metrics) {
      if (m.name == "duration") {
        duration_found = true;
        QVERIFY(std::abs(m.value - 0.58) < 1e-6);  // first to last sample, 29 periods
      }
    }
    QVERIFY(duration_found);

    // the patient's history shows it, with its metrics
    window.showScreen(ui::MainWindow::Screen::kPatients);
    window.patients()->selectPatient(demo.id);
    auto* history = child<QTableView>(*window.patients(), "patientHistory");
    QCOMPARE(history->model()->rowCount(), 1);
    const QAbstractItemModel* m = history->model();
    QCOMPARE(m->index(0, ui::SessionHistoryModel::kController).data().toString(), QStringLiteral("position"));
    QCOMPARE(m->index(0, ui::SessionHistoryModel::kResult).data().toString(), QStringLiteral("completed"));
    QCOMPARE(m->index(0, ui::SessionHistoryModel::kDuration).data().toString(), QStringLiteral("0.58"));
    QVERIFY(m->index(0, ui::SessionHistoryModel::kSupport).data().toString() != QStringLiteral("–"));
    QVERIFY(m->index(0, ui::SessionHistoryModel::kTracking).data().toString() != QStringLiteral("–"));
  }

  void exoskeletonThatDoesNotAnswerIsReportedAndNothingRuns() {
    // virtualcan with no drives on the bus: the boot times out with the master's reason
    test::UiFixture f(/*seed=*/true);
    ui::MainWindow window(*f.context);
    window.show();
    window.showScreen(ui::MainWindow::Screen::kNewSession);
    ui::NewSessionScreen& screen = *window.newSession();
    screen.findChild<QScrollArea*>()->ensureWidgetVisible(child<QRadioButton>(screen, "modeHardware"));
    clickLabel(child<QRadioButton>(screen, "modeHardware"));
    auto* plugin = child<QComboBox>(screen, "canPlugin");
    plugin->setCurrentText(QStringLiteral("virtualcan"));
    retype(child<QLineEdit>(screen, "canInterface"), QStringLiteral("tcp://localhost:35701/can0"));
    QTest::mouseClick(child<QPushButton>(screen, "startSession"), Qt::LeftButton);
    QVERIFY(screen.isStarting());
    QTRY_VERIFY_WITH_TIMEOUT(!screen.isStarting(), 60000);
    QVERIFY(!window.live()->hasSession());
    const QString message = child<QLabel>(screen, "newSessionMessage")->text();
    qInfo("%s", qPrintable(message));
    QVERIFY(message.contains(QStringLiteral("Starting the session")));
    // the planned session is kept as aborted with the reason, not left planned or running
    const auto sessions = SessionRepository(*f.db).ListAll();
    QCOMPARE(sessions.size(), std::size_t{1});
    QCOMPARE(sessions.front().status, SessionStatus::kAborted);
    QCOMPARE(sessions.front().params.mode, SessionMode::kHardware);
  }

  void invalidParametersAreShownAndNothingStarts() {
    test::UiFixture f(/*seed=*/true);
    ui::MainWindow window(*f.context);
    window.show();
    window.showScreen(ui::MainWindow::Screen::kNewSession);
    ui::NewSessionScreen& screen = *window.newSession();
    retype(child<QDoubleSpinBox>(screen, "sessionFMin"), QStringLiteral("70"));  // above f_max knee 65
    QTest::mouseClick(child<QPushButton>(screen, "startSession"), Qt::LeftButton);
    QVERIFY(!window.live()->hasSession());
    QVERIFY(child<QLabel>(screen, "message_f_min_n")->isVisible());
    retype(child<QDoubleSpinBox>(screen, "sessionFMin"), QStringLiteral("10"));
    retype(child<QDoubleSpinBox>(screen, "sessionSupport"), QStringLiteral("60"));  // harness limit 50 %
    QTest::mouseClick(child<QPushButton>(screen, "startSession"), Qt::LeftButton);
    QVERIFY(!window.live()->hasSession());
    QVERIFY(child<QLabel>(screen, "message_body_weight_support_pct")->isVisible());
    // hardware mode with an empty CAN interface: refused next to the mode, nothing planned
    retype(child<QDoubleSpinBox>(screen, "sessionSupport"), QStringLiteral("30"));
    // the form scrolled to the field typed last: bring the mode back into view, then click it
    screen.findChild<QScrollArea*>()->ensureWidgetVisible(child<QRadioButton>(screen, "modeHardware"));
    clickLabel(child<QRadioButton>(screen, "modeHardware"));
    QVERIFY(child<QRadioButton>(screen, "modeHardware")->isChecked());
    retype(child<QLineEdit>(screen, "canInterface"), QString());
    QTest::mouseClick(child<QPushButton>(screen, "startSession"), Qt::LeftButton);
    QVERIFY(!screen.isStarting());
    QVERIFY(!window.live()->hasSession());
    QVERIFY(!child<QLabel>(screen, "message_mode")->text().isEmpty());
    QVERIFY(SessionRepository(*f.db).ListAll().empty());
  }
};

QTEST_MAIN(NewSessionFlowTest)
#include "new_session_flow_test.moc"
