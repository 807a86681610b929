// Trial report: sessions of two controllers are compared and the report is exported as a PDF
// (and a CSV) off the UI thread.
#include <QFile>
#include <QPushButton>
#include <QTableWidget>
#include <QtTest>

#include "database/patient_repository.h"
#include "tests/ui/ui_fixture.h"
#include "ui/common/background_task.h"
#include "ui/trial/trial_report_screen.h"

using namespace exo;

namespace {

// a short batch session, stored like any other
int64_t runSession(ui::SessionLauncher& launcher, const Database& db, const std::string& controller,
                   uint64_t seed) {
  ui::SessionRequest r;
  r.plan.patient_id = PatientRepository(db).List().front().id;
  r.plan.params.controller = controller;
  r.plan.params.duration_s = 0.8;
  r.plan.params.body_weight_support_pct = 30;
  r.plan.params.seed = seed;
  r.realtime = false;
  r.who = "tester";
  auto session = launcher.start(r);
  const ui::SessionResult result = session->finish();
  if (!result.error.empty()) qFatal("session not stored: %s", result.error.c_str());
  return result.session_id;
}

}  // namespace

class ReportExportTest : public QObject {
  Q_OBJECT
 private slots:
  void exportWritesAPdf() {
    test::UiFixture f(/*seed=*/true);
    const std::vector<std::string> names = f.launcher->controllerNames();
    const std::string other =
        std::find(names.begin(), names.end(), "admittance") != names.end() ? "admittance" : "position";
    std::vector<int64_t> ids = {runSession(*f.launcher, *f.db, "position", 1),
                                runSession(*f.launcher, *f.db, "position", 2),
                                runSession(*f.launcher, *f.db, other, 1)};
    ui::TaskRunner tasks;
    f.context->tasks = &tasks;
    ui::TrialReportScreen screen(*f.context);
    screen.show();
    QVERIFY(QTest::qWaitForWindowExposed(&screen));
    for (int64_t id : ids) screen.setChecked(id, true);

    QSignalSpy compared(&screen, &ui::TrialReportScreen::compared);
    QTest::mouseClick(screen.findChild<QPushButton*>(QStringLiteral("compareTrials")), Qt::LeftButton);
    QVERIFY2(compared.wait(60000), qPrintable(screen.statusText()));
    auto* table = screen.findChild<QTableWidget*>(QStringLiteral("trialComparison"));
    QVERIFY(table->rowCount() > 10);
    QCOMPARE(table->columnCount(), 3 + (other == "position" ? 1 : 2));

    const QString pdf = f.dir.filePath(QStringLiteral("report.pdf"));
    QSignalSpy exported(&screen, &ui::TrialReportScreen::exported);
    screen.exportPdf(pdf);
    QVERIFY(tasks.activeCount() > 0 || exported.count() > 0);  // off the UI thread
    QVERIFY(exported.count() > 0 || exported.wait(120000));
    QVERIFY2(exported.first().at(0).toBool(), qPrintable(screen.statusText()));
    QFile file(pdf);
    QVERIFY(file.open(QIODevice::ReadOnly));
    const QByteArray bytes = file.readAll();
    QVERIFY2(bytes.startsWith("%PDF-"), "the file is a PDF");
    QVERIFY(bytes.size() > 2000);
    QVERIFY(bytes.contains("%%EOF"));

    const QString csv = f.dir.filePath(QStringLiteral("report.csv"));
    exported.clear();
    screen.exportCsv(csv);
    QVERIFY(exported.count() > 0 || exported.wait(60000));
    QVERIFY2(exported.first().at(0).toBool(), qPrintable(screen.statusText()));
    QFile text(csv);
    QVERIFY(text.open(QIODevice::ReadOnly));
    const QByteArray content = text.readAll();
    QVERIFY(content.contains("position"));
    QVERIFY(content.count('\n') > 10);
  }

  void exportToAnUnwritablePlaceSaysSo() {
    test::UiFixture f(/*seed=*/true);
    const int64_t id = runSession(*f.launcher, *f.db, "position", 1);
    ui::TaskRunner tasks;
    f.context->tasks = &tasks;
    ui::TrialReportScreen screen(*f.context);
    screen.setChecked(id, true);
    QSignalSpy exported(&screen, &ui::TrialReportScreen::exported);
    screen.exportPdf(QStringLiteral("/nonexistent-folder/report.pdf"));
    QVERIFY(exported.wait(60000));
    QVERIFY(!exported.first().at(0).toBool());
    QVERIFY(!screen.statusText().isEmpty());
  }
};

QTEST_MAIN(ReportExportTest)
#include "report_export_test.moc"
