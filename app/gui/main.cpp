// exobalance: the clinician's application (Qt Widgets). The only place that builds the parts
// of the GUI and connects them (DESIGN.md "Layout").
//
//   exobalance [--db FILE] [--settings FILE] [--screenshot-dir DIR]
//              [--measure-live SECONDS [--control-hz HZ] [--can-plugin P --can-interface I]]
//              [--hw-config FILE]

#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QMessageBox>
#include <QTimer>
#include <cstdio>
#include <memory>

#include "app/gui/demo_data.h"
#include "app/gui/gui_automation.h"
#include "app/gui/session_launcher.h"
#include "core/gait/reference_gait.h"
#include "core/install/data_dirs.h"
#include "core/sim/mujoco_handles.h"
#include "database/database.h"
#include "ui/main_window.h"
#include "ui/settings/ui_settings.h"
#include "ui/ui_context.h"

int main(int argc, char** argv) {
  QElapsedTimer startup;
  startup.start();
  // software GL (OSMesa/llvmpipe): one rasteriser thread leaves the second core to the control
  // loop and the UI (DESIGN.md "Facts": two cores)
  if (qEnvironmentVariableIsEmpty("LP_NUM_THREADS")) qputenv("LP_NUM_THREADS", "1");
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("ExoBalance"));
  QApplication::setOrganizationName(QStringLiteral("ExoBalance"));
  QApplication::setApplicationVersion(QStringLiteral("0.1.0"));

  QCommandLineParser parser;
  parser.setApplicationDescription(QApplication::translate("main", "ExoBalance: balance training with a lower-limb exoskeleton."));
  parser.addHelpOption();
  parser.addVersionOption();
  QCommandLineOption dbOption(QStringLiteral("db"), QApplication::translate("main", "Database file (default: Settings, else the data folder)."),
                              QStringLiteral("file"));
  QCommandLineOption settingsOption(QStringLiteral("settings"), QApplication::translate("main", "Settings file (INI)."),
                                    QStringLiteral("file"));
  QCommandLineOption shotsOption(QStringLiteral("screenshot-dir"),
                                 QApplication::translate("main", "Visit each screen, write <dir>/<screen>.png and quit."),
                                 QStringLiteral("dir"));
  QCommandLineOption measureOption(QStringLiteral("measure-live"),
                                   QApplication::translate("main", "Run a demo session with the live view for N seconds, print frames/s, overruns and start-up time, quit."),
                                   QStringLiteral("seconds"));
  QCommandLineOption rateOption(QStringLiteral("control-hz"),
                                QApplication::translate("main", "Control rate of the --measure-live session (default 50)."),
                                QStringLiteral("hz"), QStringLiteral("50"));
  QCommandLineOption canPluginOption(QStringLiteral("can-plugin"),
                                     QApplication::translate("main", "With --measure-live: run on the exoskeleton over this Qt CAN plugin."),
                                     QStringLiteral("plugin"), QStringLiteral("socketcan"));
  QCommandLineOption canInterfaceOption(QStringLiteral("can-interface"),
                                        QApplication::translate("main", "With --measure-live: the exoskeleton's CAN interface (e.g. can0)."),
                                        QStringLiteral("interface"));
  QCommandLineOption hwConfigOption(QStringLiteral("hw-config"),
                                    QApplication::translate("main", "The exoskeleton's drive configuration (default: resources/hw/exo_drives.json)."),
                                    QStringLiteral("file"), QString::fromStdString(exo::gui::GuiSessionLauncher::DefaultHwConfigPath()));
  parser.addOptions({dbOption, settingsOption, shotsOption, measureOption, rateOption, canPluginOption,
                     canInterfaceOption, hwConfigOption});
  parser.process(app);

  exo::ui::UiSettings settings(parser.value(settingsOption));
  QString dbFile = parser.value(dbOption);
  if (dbFile.isEmpty()) dbFile = settings.databaseFile();
  if (dbFile.isEmpty()) dbFile = exo::ui::UiSettings::defaultDatabaseFile();
  QDir().mkpath(QFileInfo(dbFile).absolutePath());
  const QString who = qEnvironmentVariable("USER", QStringLiteral("clinician"));

  std::unique_ptr<exo::Database> db;
  std::shared_ptr<const exo::ReferenceGait> gait;
  try {
    db = std::make_unique<exo::Database>(dbFile.toStdString());
    const exo::gui::SeedReport seed =
        exo::gui::seedDemoData(*db, exo::ResourceDir() + "/protocols", who.toStdString());
    if (!seed.errors.empty()) std::fprintf(stderr, "exobalance: %s", seed.errors.c_str());
    gait = std::make_shared<const exo::ReferenceGait>(exo::ReferenceGait::LoadDeepMimic(exo::DefaultGaitPath()));
  } catch (const std::exception& e) {
    QMessageBox::critical(nullptr, QApplication::translate("main", "ExoBalance cannot start"),
                          QApplication::translate("main", "ExoBalance could not open its data: %1\n\nCheck the database file "
                                                          "(%2) in the settings or start with --db FILE.")
                              .arg(QString::fromUtf8(e.what()), dbFile));
    return 1;
  }
  if (!db->interrupted_at_open().empty()) {
    std::fprintf(stderr, "exobalance: %zu session(s) left running by a previous run were marked interrupted\n",
                 db->interrupted_at_open().size());
  }

  exo::gui::GuiSessionLauncher launcher(db->file_name(), gait, parser.value(hwConfigOption).toStdString());
  exo::ui::UiContext context{*db, launcher, settings, nullptr, who};
  exo::ui::MainWindow window(context);
  window.show();

  if (parser.isSet(shotsOption)) {
    exo::gui::startScreenshotTour(window, context, parser.value(shotsOption));
  } else if (parser.isSet(measureOption)) {
    bool ok = false;
    const double seconds = parser.value(measureOption).toDouble(&ok);
    const double hz = parser.value(rateOption).toDouble();
    if (!ok || seconds <= 0 || hz < 10 || hz > 200) {
      std::fprintf(stderr, "exobalance: --measure-live needs a positive number of seconds and --control-hz 10..200\n");
      return 2;
    }
    // "usable": the window is shown and the event loop runs
    const QString plugin = parser.value(canPluginOption), canInterface = parser.value(canInterfaceOption);
    QTimer::singleShot(0, &window, [&window, &context, seconds, hz, &startup, plugin, canInterface] {
      exo::gui::startLiveMeasurement(window, context, seconds, 1.0 / hz, startup.elapsed(), plugin, canInterface);
    });
  } else if (!db->interrupted_at_open().empty()) {
    QTimer::singleShot(0, &window, [&window, &db] {
      QMessageBox::information(&window, QApplication::translate("main", "Interrupted sessions"),
                               QApplication::translate("main", "%n session(s) were still running when ExoBalance "
                                                               "last stopped unexpectedly. They are marked "
                                                               "interrupted; their recordings up to that moment "
                                                               "are kept.", nullptr,
                                                       static_cast<int>(db->interrupted_at_open().size())));
    });
  }
  return app.exec();
}
