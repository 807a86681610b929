#include "ui/settings/ui_settings.h"

#include <QDir>
#include <QStandardPaths>

namespace exo::ui {

UiSettings::UiSettings(const QString& file, QObject* parent)
    : QObject(parent),
      settings_(file.isEmpty()
                    ? std::make_unique<QSettings>(QSettings::IniFormat, QSettings::UserScope,
                                                  QStringLiteral("ExoBalance"),
                                                  QStringLiteral("exobalance"))
                    : std::make_unique<QSettings>(file, QSettings::IniFormat)) {}

QString UiSettings::databaseFile() const {
  return settings_->value(QStringLiteral("database/file")).toString();
}
void UiSettings::setDatabaseFile(const QString& path) {
  settings_->setValue(QStringLiteral("database/file"), path);
}

QString UiSettings::canPlugin() const {
  return settings_->value(QStringLiteral("can/plugin"), QStringLiteral("socketcan")).toString();
}
void UiSettings::setCanPlugin(const QString& plugin) {
  if (plugin == canPlugin()) return;
  settings_->setValue(QStringLiteral("can/plugin"), plugin);
  emit canConnectionChanged(plugin, canInterface());
}

QString UiSettings::canInterface() const {
  return settings_->value(QStringLiteral("can/interface"), QStringLiteral("can0")).toString();
}
void UiSettings::setCanInterface(const QString& interface) {
  if (interface == canInterface()) return;
  settings_->setValue(QStringLiteral("can/interface"), interface);
  emit canConnectionChanged(canPlugin(), interface);
}

AngleUnit UiSettings::angleUnit() const {
  return settings_->value(QStringLiteral("display/angles"), QStringLiteral("degrees")).toString() ==
                 QStringLiteral("radians")
             ? AngleUnit::kRadians
             : AngleUnit::kDegrees;
}
void UiSettings::setAngleUnit(AngleUnit unit) {
  if (unit == angleUnit()) return;
  settings_->setValue(QStringLiteral("display/angles"),
                      unit == AngleUnit::kRadians ? QStringLiteral("radians") : QStringLiteral("degrees"));
  emit angleUnitChanged(unit);
}

bool UiSettings::save() {
  settings_->sync();
  return settings_->status() == QSettings::NoError;
}

QString UiSettings::defaultDatabaseFile() {
  QString dir = QStandardPaths::writableLocation(QStandardPaths::GenericDataLocation);
  if (dir.isEmpty()) dir = QDir::homePath() + QStringLiteral("/.local/share");
  return dir + QStringLiteral("/exobalance/exobalance.db");
}

}  // namespace exo::ui
