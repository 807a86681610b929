#include "ui/settings/settings_screen.h"

#include <QButtonGroup>
#include <QComboBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRadioButton>
#include <QVBoxLayout>

#include "ui/settings/ui_settings.h"

namespace exo::ui {

SettingsScreen::SettingsScreen(UiContext& context, QWidget* parent)
    : QWidget(parent),
      context_(context),
      database_(new QLineEdit),
      current_(new QLabel),
      plugin_(new QComboBox),
      interface_(new QLineEdit),
      degrees_(new QRadioButton(tr("degrees (°)"))),
      radians_(new QRadioButton(tr("radians (rad)"))),
      status_(new QLabel) {
  setObjectName(QStringLiteral("settingsScreen"));
  status_->setObjectName(QStringLiteral("settingsStatus"));
  status_->setWordWrap(true);
  UiSettings& s = context_.settings;
  database_->setObjectName(QStringLiteral("settingsDatabase"));
  database_->setText(s.databaseFile().isEmpty() ? UiSettings::defaultDatabaseFile() : s.databaseFile());
  current_->setText(tr("In use now: %1").arg(context_.databaseFile()));
  current_->setWordWrap(true);
  current_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  plugin_->setObjectName(QStringLiteral("settingsCanPlugin"));
  plugin_->setEditable(true);
  plugin_->addItems({QStringLiteral("socketcan"), QStringLiteral("virtualcan")});
  plugin_->setCurrentText(s.canPlugin());
  interface_->setObjectName(QStringLiteral("settingsCanInterface"));
  interface_->setText(s.canInterface());
  degrees_->setObjectName(QStringLiteral("settingsDegrees"));
  radians_->setObjectName(QStringLiteral("settingsRadians"));
  (s.angleUnit() == AngleUnit::kDegrees ? degrees_ : radians_)->setChecked(true);
  auto* units = new QButtonGroup(this);
  units->addButton(degrees_);
  units->addButton(radians_);
  auto* browse = new QPushButton(tr("Browse…"));
  auto* apply = new QPushButton(tr("&Apply"));
  apply->setObjectName(QStringLiteral("settingsApply"));

  auto* dbBox = new QGroupBox(tr("Database"));
  auto* dbForm = new QFormLayout(dbBox);
  auto* dbRow = new QHBoxLayout;
  dbRow->addWidget(database_, 1);
  dbRow->addWidget(browse);
  dbForm->addRow(tr("Database file"), dbRow);
  dbForm->addRow(QString(), current_);
  dbForm->addRow(QString(), new QLabel(tr("A new file takes effect at the next start; it is created "
                                          "with the demo patient and the paper's protocols.")));
  auto* canBox = new QGroupBox(tr("Exoskeleton connection (CAN bus)"));
  auto* canForm = new QFormLayout(canBox);
  canForm->addRow(tr("Qt CAN plugin"), plugin_);
  canForm->addRow(tr("Interface"), interface_);
  canForm->addRow(QString(), new QLabel(tr("socketcan + can0 for the exoskeleton; virtualcan + "
                                           "tcp://localhost:35468/can0 for a bench test.")));
  auto* unitBox = new QGroupBox(tr("Display"));
  auto* unitForm = new QFormLayout(unitBox);
  auto* unitRow = new QHBoxLayout;
  unitRow->addWidget(degrees_);
  unitRow->addWidget(radians_);
  unitRow->addStretch(1);
  unitForm->addRow(tr("Joint angles in"), unitRow);

  auto* layout = new QVBoxLayout(this);
  auto* heading = new QLabel(tr("Settings"));
  QFont f = heading->font();
  f.setBold(true);
  f.setPointSizeF(f.pointSizeF() * 1.3);
  heading->setFont(f);
  layout->addWidget(heading);
  layout->addWidget(dbBox);
  layout->addWidget(canBox);
  layout->addWidget(unitBox);
  auto* applyRow = new QHBoxLayout;
  applyRow->addWidget(status_, 1);
  applyRow->addWidget(apply);
  layout->addLayout(applyRow);
  layout->addStretch(1);

  connect(browse, &QPushButton::clicked, this, &SettingsScreen::onBrowse);
  connect(apply, &QPushButton::clicked, this, &SettingsScreen::onApply);
  connect(degrees_, &QRadioButton::toggled, this, [this](bool on) {
    context_.settings.setAngleUnit(on ? AngleUnit::kDegrees : AngleUnit::kRadians);
  });
}

void SettingsScreen::onBrowse() {
  const QString f = QFileDialog::getSaveFileName(this, tr("Database file"), database_->text(),
                                                 tr("ExoBalance databases (*.db)"), nullptr,
                                                 QFileDialog::DontConfirmOverwrite);
  if (!f.isEmpty()) database_->setText(f);
}

void SettingsScreen::onApply() {
  UiSettings& s = context_.settings;
  const QString db = database_->text().trimmed();
  const QString before = s.databaseFile();
  s.setDatabaseFile(db == UiSettings::defaultDatabaseFile() ? QString() : db);
  // only a changed preference announces a change (the file in use may come from --db)
  const bool dbChanged = s.databaseFile() != before && db != context_.databaseFile();
  s.setCanPlugin(plugin_->currentText().trimmed());
  s.setCanInterface(interface_->text().trimmed());
  if (!s.save()) {
    status_->setText(tr("The settings could not be written to %1: they apply until ExoBalance "
                        "is closed. Check that the file and its folder are writable.")
                         .arg(s.fileName()));
    return;
  }
  status_->setText(dbChanged ? tr("Saved. The database file changes at the next start.") : tr("Saved."));
}

}  // namespace exo::ui
