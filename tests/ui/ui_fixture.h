#pragma once
// What every GUI test needs: a fresh database file, the GUI's session launcher on it, settings
// in a temporary file, and the context the screens are built on.

#include <QDir>
#include <QLocale>
#include <QTemporaryDir>
#include <memory>
#include <string>

#include "app/gui/demo_data.h"
#include "app/gui/session_launcher.h"
#include "core/gait/reference_gait.h"
#include "core/sim/mujoco_handles.h"
#include "database/database.h"
#include "ui/settings/ui_settings.h"
#include "ui/ui_context.h"

namespace exo::test {

struct UiFixture {
  QTemporaryDir dir{QDir(qEnvironmentVariable("EXO_TEST_TMP", QDir::tempPath())).filePath(QStringLiteral("ui-XXXXXX"))};
  std::unique_ptr<Database> db;
  std::shared_ptr<const ReferenceGait> gait;
  std::unique_ptr<gui::GuiSessionLauncher> launcher;
  std::unique_ptr<ui::UiSettings> settings;
  std::unique_ptr<ui::UiContext> context;

  /// `seed`: the first-start data (demo patient, the paper's protocols).
  explicit UiFixture(bool seed = false) {
    QDir().mkpath(QDir(dir.path()).absolutePath());
    db = std::make_unique<Database>(dir.filePath(QStringLiteral("exo.db")).toStdString());
    if (seed) gui::seedDemoData(*db, std::string(EXO_RESOURCE_DIR) + "/protocols", "test");
    gait = std::make_shared<const ReferenceGait>(ReferenceGait::LoadDeepMimic(DefaultGaitPath()));
    launcher = std::make_unique<gui::GuiSessionLauncher>(db->file_name(), gait);
    settings = std::make_unique<ui::UiSettings>(dir.filePath(QStringLiteral("settings.ini")));
    context = std::make_unique<ui::UiContext>(ui::UiContext{*db, *launcher, *settings, nullptr,
                                                            QStringLiteral("tester")});
  }
};

/// Decimal point '.' in every spin box the tests type into.
inline void useCLocale() { QLocale::setDefault(QLocale::c()); }

}  // namespace exo::test
