#pragma once
// What every screen is given by the main window: the UI thread's database connection, the
// session launcher, the preferences and the background-task runner. Owned by app/gui's main().

#include <QString>

#include "database/database.h"

namespace exo::ui {

class SessionLauncher;
class TaskRunner;
class UiSettings;

/// References the screens use; all outlive the main window. UI thread.
struct UiContext {
  const Database& db;          ///< the UI thread's connection (workers open their own)
  SessionLauncher& launcher;   ///< starts sessions
  UiSettings& settings;        ///< preferences
  TaskRunner* tasks = nullptr; ///< long work off the UI thread (set by the main window)
  QString who = QStringLiteral("clinician");  ///< audit actor

  /// Path workers open their own connections with.
  QString databaseFile() const { return QString::fromStdString(db.file_name()); }
};

}  // namespace exo::ui
