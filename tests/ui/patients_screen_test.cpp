// Patients screen: creating and editing a patient with the keyboard and the mouse stores it;
// invalid input shows a message next to its field and stores nothing; search filters the list;
// the progress tab plots the patient's sessions over time.
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTabWidget>
#include <QTableView>
#include <QtTest>

#include "database/audit_log.h"
#include "database/patient_repository.h"
#include "tests/ui/ui_fixture.h"
#include "tests/ui/widget_input.h"
#include "ui/patients/patients_screen.h"
#include "ui/patients/progress_view.h"

using namespace exo;
using test::child;
using test::retype;

namespace {

void clickRow(QTableView* view, int row) {
  const QRect r = view->visualRect(view->model()->index(row, 0));
  QTest::mouseClick(view->viewport(), Qt::LeftButton, {}, r.center());
}

}  // namespace

class PatientsScreenTest : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { test::useCLocale(); }

  void createAndEditThroughTheWidgets() {
    test::UiFixture f;
    ui::PatientsScreen screen(*f.context);
    screen.show();
    QVERIFY(QTest::qWaitForWindowExposed(&screen));

    QTest::mouseClick(child<QPushButton>(screen, "newPatient"), Qt::LeftButton);
    retype(child<QLineEdit>(screen, "patientCode"), QStringLiteral("P-0042"));
    retype(child<QLineEdit>(screen, "patientName"), QStringLiteral("Ada Tester"));
    retype(child<QSpinBox>(screen, "patientBirthYear"), QStringLiteral("1975"));
    retype(child<QDoubleSpinBox>(screen, "patientHeight"), QStringLiteral("1.82"));
    retype(child<QDoubleSpinBox>(screen, "patientWeight"), QStringLiteral("81.5"));
    retype(child<QDoubleSpinBox>(screen, "patientThigh"), QStringLiteral("0.46"));
    retype(child<QLineEdit>(screen, "patientDiagnosis"), QStringLiteral("stroke, left hemiparesis"));
    QTest::mouseClick(child<QPushButton>(screen, "savePatient"), Qt::LeftButton);

    PatientRepository repo(*f.db);
    std::vector<Patient> all = repo.List();
    QCOMPARE(all.size(), std::size_t{1});
    const Patient stored = all.front();
    QCOMPARE(QString::fromStdString(stored.code), QStringLiteral("P-0042"));
    QCOMPARE(QString::fromStdString(stored.name), QStringLiteral("Ada Tester"));
    QCOMPARE(stored.birth_year, 1975);
    QCOMPARE(stored.height_m, 1.82);
    QCOMPARE(stored.weight_kg, 81.5);
    QVERIFY(stored.thigh_length_m.has_value());
    QCOMPARE(*stored.thigh_length_m, 0.46);
    QVERIFY(!stored.shank_length_m.has_value());  // "not measured"
    QCOMPARE(QString::fromStdString(stored.diagnosis), QStringLiteral("stroke, left hemiparesis"));
    auto* list = child<QTableView>(screen, "patientList");
    QCOMPARE(list->model()->rowCount(), 1);

    // a second patient, then back to the first by clicking its row, and edit it
    QTest::mouseClick(child<QPushButton>(screen, "newPatient"), Qt::LeftButton);
    retype(child<QLineEdit>(screen, "patientCode"), QStringLiteral("P-0043"));
    QTest::mouseClick(child<QPushButton>(screen, "savePatient"), Qt::LeftButton);
    QCOMPARE(repo.List().size(), std::size_t{2});
    clickRow(list, 0);  // sorted by code: P-0042 first
    QCOMPARE(child<QLineEdit>(screen, "patientCode")->text(), QStringLiteral("P-0042"));
    retype(child<QDoubleSpinBox>(screen, "patientWeight"), QStringLiteral("79"));
    child<QLineEdit>(screen, "patientDiagnosis")->setFocus();
    QTest::keyClicks(child<QLineEdit>(screen, "patientDiagnosis"), QStringLiteral(" (chronic)"));
    QTest::mouseClick(child<QPushButton>(screen, "savePatient"), Qt::LeftButton);

    const Patient edited = repo.Get(stored.id);
    QCOMPARE(edited.weight_kg, 79.0);
    QCOMPARE(QString::fromStdString(edited.diagnosis), QStringLiteral("stroke, left hemiparesis (chronic)"));
    QCOMPARE(edited.height_m, 1.82);  // untouched fields unchanged
    bool audited = false;
    for (const AuditEntry& e : AuditLog(*f.db).List("patients", stored.id)) {
      audited |= e.action == "update" && e.who == "tester";
    }
    QVERIFY2(audited, "the edit is in the audit log under the clinician's name");
  }

  void invalidInputIsShownNextToTheFieldAndNotStored_data() {
    QTest::addColumn<QString>("widget");
    QTest::addColumn<QString>("text");
    QTest::addColumn<QString>("field");
    QTest::newRow("empty code") << "patientCode" << "" << "code";
    QTest::newRow("code with surrounding blanks") << "patientCode" << " P-1" << "code";
    QTest::newRow("height below 0.5 m") << "patientHeight" << "0.3" << "height_m";
    QTest::newRow("weight below 20 kg") << "patientWeight" << "12" << "weight_kg";
    QTest::newRow("thigh below 0.15 m") << "patientThigh" << "0.1" << "thigh_length_m";
  }
  void invalidInputIsShownNextToTheFieldAndNotStored() {
    QFETCH(QString, widget);
    QFETCH(QString, text);
    QFETCH(QString, field);
    test::UiFixture f;
    ui::PatientsScreen screen(*f.context);
    screen.show();
    QVERIFY(QTest::qWaitForWindowExposed(&screen));
    retype(child<QLineEdit>(screen, "patientCode"), QStringLiteral("P-0100"));
    retype(screen.findChild<QWidget*>(widget), text);
    QTest::mouseClick(child<QPushButton>(screen, "savePatient"), Qt::LeftButton);
    auto* message = screen.findChild<QLabel*>(QStringLiteral("message_") + field);
    QVERIFY(message);
    QVERIFY2(message->isVisible(), qPrintable(QStringLiteral("no message next to ") + field));
    QVERIFY(!message->text().isEmpty());
    QVERIFY(PatientRepository(*f.db).List().empty());
    // correcting the value and saving again stores the patient and clears the message
    if (field == QLatin1String("code")) {
      retype(child<QLineEdit>(screen, "patientCode"), QStringLiteral("P-0100"));
    } else if (field == QLatin1String("thigh_length_m")) {
      retype(screen.findChild<QWidget*>(widget), QStringLiteral("0.45"));
    } else if (field == QLatin1String("height_m")) {
      retype(screen.findChild<QWidget*>(widget), QStringLiteral("1.7"));
    } else {
      retype(screen.findChild<QWidget*>(widget), QStringLiteral("70"));
    }
    QTest::mouseClick(child<QPushButton>(screen, "savePatient"), Qt::LeftButton);
    QCOMPARE(PatientRepository(*f.db).List().size(), std::size_t{1});
    QVERIFY(!message->isVisible());
  }

  void duplicateCodeIsRefused() {
    test::UiFixture f;
    Patient p;
    p.code = "P-7";
    p.birth_year = 1960;
    p.height_m = 1.7;
    p.weight_kg = 70;
    PatientRepository(*f.db).Add(p, "test");
    ui::PatientsScreen screen(*f.context);
    screen.show();
    QTest::mouseClick(child<QPushButton>(screen, "newPatient"), Qt::LeftButton);
    retype(child<QLineEdit>(screen, "patientCode"), QStringLiteral("p-7"));  // case-insensitive
    QTest::mouseClick(child<QPushButton>(screen, "savePatient"), Qt::LeftButton);
    QVERIFY(child<QLabel>(screen, "message_code")->isVisible());
    QCOMPARE(PatientRepository(*f.db).List().size(), std::size_t{1});
  }

  void searchFiltersTheList() {
    test::UiFixture f;
    PatientRepository repo(*f.db);
    for (const char* code : {"A-1", "B-2", "C-3"}) {
      Patient p;
      p.code = code;
      p.name = std::string("Name ") + code;
      p.birth_year = 1970;
      p.height_m = 1.7;
      p.weight_kg = 70;
      p.diagnosis = code[0] == 'B' ? "spinal cord injury" : "stroke";
      repo.Add(p, "test");
    }
    ui::PatientsScreen screen(*f.context);
    screen.show();
    auto* list = child<QTableView>(screen, "patientList");
    QCOMPARE(list->model()->rowCount(), 3);
    QTest::keyClicks(child<QLineEdit>(screen, "patientSearch"), QStringLiteral("SPINAL"));
    QCOMPARE(list->model()->rowCount(), 1);
    QCOMPARE(list->model()->index(0, 0).data().toString(), QStringLiteral("B-2"));
  }

  // issue 20 §3: the patient's sessions over time, one point per session, by controller
  void progressTabShowsTheSessionsOverTime() {
    test::UiFixture f(/*seed=*/true);
    const Patient demo = *PatientRepository(*f.db).FindByCode("DEMO-001");
    for (const char* controller : {"position", "admittance"}) {
      ui::SessionRequest request;
      request.plan.patient_id = demo.id;
      request.plan.params.controller = controller;
      request.plan.params.duration_s = 1;
      request.plan.params.walking_speed_mps = 1;
      request.realtime = false;
      const ui::SessionResult r = f.launcher->start(request)->finish();
      QVERIFY2(r.error.empty() && r.metrics_stored, r.error.c_str());
    }
    ui::PatientsScreen screen(*f.context);
    screen.resize(1000, 800);
    screen.show();
    QVERIFY(QTest::qWaitForWindowExposed(&screen));
    screen.selectPatient(demo.id);
    auto* tabs = child<QTabWidget>(screen, "patientHistoryTabs");
    QCOMPARE(tabs->tabText(1), QStringLiteral("Progress"));
    tabs->setCurrentIndex(1);
    auto* progress = child<ui::ProgressView>(screen, "patientProgress");
    QCOMPARE(progress->progress().points.size(), std::size_t{2});
    QCOMPARE(progress->progress().controllers,
             (std::vector<std::string>{"position", "admittance"}));
    // the plots are drawn: the position controller's colour is on the screen
    const QImage shot = progress->grab().toImage();
    int blue = 0;
    for (int y = 0; y < shot.height(); ++y) {
      for (int x = 0; x < shot.width(); ++x) blue += shot.pixelColor(x, y) == QColor(31, 119, 180);
    }
    QVERIFY2(blue > 20, qPrintable(QString::number(blue)));
  }
};

QTEST_MAIN(PatientsScreenTest)
#include "patients_screen_test.moc"
