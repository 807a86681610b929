// The Settings screen through its widgets: the CAN plugin and interface are written to the
// settings file and prefill the New session screen; degrees or radians switch the live charts
// at once and survive a restart; a settings file that cannot be written is said, not hidden.
#include <QChartView>
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRadioButton>
#include <QtTest>

#include "tests/ui/ui_fixture.h"
#include "tests/ui/widget_input.h"
#include "ui/main_window.h"
#include "ui/session/live_session_screen.h"
#include "ui/session/new_session_screen.h"
#include "ui/settings/settings_screen.h"

using namespace exo;
using test::child;
using test::retype;
using test::clickLabel;

namespace {

// titles of the live view's charts
QStringList liveChartTitles(ui::MainWindow& window) {
  QStringList titles;
  for (QChartView* v : window.live()->findChildren<QChartView*>()) titles << v->chart()->title();
  return titles;
}

}  // namespace

class SettingsScreenTest : public QObject {
  Q_OBJECT
 private slots:
  void canConnectionIsSavedAndPrefillsNewSession() {
    test::UiFixture f(/*seed=*/true);
    ui::MainWindow window(*f.context);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    window.showScreen(ui::MainWindow::Screen::kSettings);
    ui::SettingsScreen& screen = *window.settingsScreen();
    auto* plugin = child<QComboBox>(screen, "settingsCanPlugin");
    plugin->setFocus();
    plugin->lineEdit()->selectAll();
    QTest::keyClicks(plugin->lineEdit(), QStringLiteral("virtualcan"));
    retype(child<QLineEdit>(screen, "settingsCanInterface"), QStringLiteral("tcp://127.0.0.1:35999/can1"));
    QTest::mouseClick(child<QPushButton>(screen, "settingsApply"), Qt::LeftButton);
    QCOMPARE(child<QLabel>(screen, "settingsStatus")->text(), QStringLiteral("Saved."));

    // the New session screen plans hardware sessions on the saved connection
    ui::NewSessionScreen& session = *window.newSession();
    QCOMPARE(child<QComboBox>(session, "canPlugin")->currentText(), QStringLiteral("virtualcan"));
    QCOMPARE(child<QLineEdit>(session, "canInterface")->text(), QStringLiteral("tcp://127.0.0.1:35999/can1"));

    // and the file holds them (a new start reads them)
    const QString file = f.dir.filePath(QStringLiteral("settings.ini"));
    QSettings disk(file, QSettings::IniFormat);
    QCOMPARE(disk.value(QStringLiteral("can/plugin")).toString(), QStringLiteral("virtualcan"));
    QCOMPARE(disk.value(QStringLiteral("can/interface")).toString(), QStringLiteral("tcp://127.0.0.1:35999/can1"));
  }

  void newDatabaseFileIsForTheNextStart() {
    test::UiFixture f(/*seed=*/true);
    ui::MainWindow window(*f.context);
    window.show();
    ui::SettingsScreen& screen = *window.settingsScreen();
    const QString other = f.dir.filePath(QStringLiteral("clinic-b.db"));
    retype(child<QLineEdit>(screen, "settingsDatabase"), other);
    QTest::mouseClick(child<QPushButton>(screen, "settingsApply"), Qt::LeftButton);
    QCOMPARE(child<QLabel>(screen, "settingsStatus")->text(),
             QStringLiteral("Saved. The database file changes at the next start."));
    QCOMPARE(f.settings->databaseFile(), other);
    QCOMPARE(f.context->databaseFile(), f.dir.filePath(QStringLiteral("exo.db")));  // still in use
  }

  void angleUnitSwitchesTheChartsAndIsKept() {
    test::UiFixture f(/*seed=*/true);
    {
      ui::MainWindow window(*f.context);
      window.show();
      QVERIFY(QTest::qWaitForWindowExposed(&window));
      QVERIFY(liveChartTitles(window).filter(QStringLiteral("(°)")).size() == 4);  // the default
      window.showScreen(ui::MainWindow::Screen::kSettings);
      ui::SettingsScreen& screen = *window.settingsScreen();
      clickLabel(child<QRadioButton>(screen, "settingsRadians"));
      QCOMPARE(f.settings->angleUnit(), ui::AngleUnit::kRadians);
      const QStringList titles = liveChartTitles(window);
      QVERIFY2(titles.filter(QStringLiteral("(rad)")).size() == 4, qPrintable(titles.join(QStringLiteral(", "))));
      QVERIFY(titles.filter(QStringLiteral("(°)")).isEmpty());
      QTest::mouseClick(child<QPushButton>(screen, "settingsApply"), Qt::LeftButton);
    }
    f.settings.reset();  // the next start
    ui::UiSettings again(f.dir.filePath(QStringLiteral("settings.ini")));
    QCOMPARE(again.angleUnit(), ui::AngleUnit::kRadians);
  }

  void unwritableSettingsFileIsSaid() {
    test::UiFixture f(/*seed=*/true);
    // a settings file where no one can create it, not even root (procfs)
    ui::UiSettings unwritable(QStringLiteral("/proc/exobalance-test/settings.ini"));
    ui::UiContext context{*f.db, *f.launcher, unwritable, nullptr, QStringLiteral("tester")};
    ui::SettingsScreen screen(context);
    screen.show();
    retype(child<QLineEdit>(screen, "settingsCanInterface"), QStringLiteral("can1"));
    QTest::mouseClick(child<QPushButton>(screen, "settingsApply"), Qt::LeftButton);
    const QString text = child<QLabel>(screen, "settingsStatus")->text();
    QVERIFY2(text.contains(QStringLiteral("could not be written")), qPrintable(text));
    QCOMPARE(unwritable.canInterface(), QStringLiteral("can1"));  // still applies in this run
  }
};

QTEST_MAIN(SettingsScreenTest)
#include "settings_screen_test.moc"
