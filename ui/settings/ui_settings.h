#pragma once
// The clinician's preferences (Settings screen), kept in a QSettings file. Display and
// connection preferences only; no clinical data.

#include <QObject>
#include <QSettings>
#include <QString>
#include <memory>

#include "ui/common/units.h"

namespace exo::ui {

/// Preferences with their defaults. UI thread.
class UiSettings : public QObject {
  Q_OBJECT
 public:
  /// Reads and writes the INI file `file` (tests: a temporary file); empty: the user's
  /// configuration directory (~/.config/ExoBalance/exobalance.conf).
  explicit UiSettings(const QString& file = QString(), QObject* parent = nullptr);

  /// Database file opened at start-up ("" = the default data location).
  QString databaseFile() const;
  void setDatabaseFile(const QString& path);
  /// Qt SerialBus plugin of the CAN bus ("socketcan" for a real bus, "virtualcan" for tests).
  QString canPlugin() const;
  /// Stores `plugin`; emits canConnectionChanged() when it differs.
  void setCanPlugin(const QString& plugin);
  /// CAN interface name ("can0", or "tcp://localhost:35468/can0" for virtualcan).
  QString canInterface() const;
  /// Stores `interface`; emits canConnectionChanged() when it differs.
  void setCanInterface(const QString& interface);
  /// Unit of displayed angles.
  AngleUnit angleUnit() const;
  void setAngleUnit(AngleUnit unit);

  /// Writes the preferences to the file now; false when it could not be written (read-only
  /// file or folder), the values then live only until the application ends.
  bool save();
  /// The settings file, for messages.
  QString fileName() const { return settings_->fileName(); }

  /// The default database file: <AppDataLocation>/exobalance.db.
  static QString defaultDatabaseFile();

 signals:
  /// The angle unit changed: screens redraw their angles.
  void angleUnitChanged(exo::ui::AngleUnit unit);
  /// The CAN plugin or interface changed: the New session screen takes them over.
  void canConnectionChanged(const QString& plugin, const QString& interface);

 private:
  std::unique_ptr<QSettings> settings_;
};

}  // namespace exo::ui
