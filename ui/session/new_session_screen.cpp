#include "ui/session/new_session_screen.h"

#include <QButtonGroup>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QRadioButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QVBoxLayout>

#include "core/control/safety_supervisor.h"
#include "core/sim/exo_simulation.h"
#include "database/database_error.h"
#include "database/patient_repository.h"
#include "database/protocol_repository.h"
#include "database/validation.h"
#include "ui/common/background_task.h"
#include "ui/common/user_message.h"
#include "ui/settings/ui_settings.h"

namespace exo::ui {
namespace {

// the simulation's harness carries at most half the body weight (core/sim SimConfig)
constexpr double kMaxSimulatedSupportPct = 50;

QDoubleSpinBox* number(double min, double max, double value, int decimals, const QString& suffix,
                       const char* name) {
  auto* s = new QDoubleSpinBox;
  s->setRange(min, max);
  s->setDecimals(decimals);
  s->setValue(value);
  s->setSuffix(suffix);
  s->setObjectName(QString::fromLatin1(name));
  return s;
}

QLabel* note(const QString& text) {
  auto* l = new QLabel(text);
  l->setWordWrap(true);
  l->setStyleSheet(QStringLiteral("color: #555;"));
  return l;
}

}  // namespace

NewSessionScreen::NewSessionScreen(UiContext& context, QWidget* parent)
    : QWidget(parent),
      context_(context),
      general_(new QLabel),
      patient_(new QComboBox),
      protocol_(new QComboBox),
      controller_(new QComboBox),
      simulation_(new QRadioButton(tr("Simulation (MuJoCo model)"))),
      hardware_(new QRadioButton(tr("Exoskeleton (CAN bus)"))),
      canPlugin_(new QComboBox),
      canInterface_(new QLineEdit),
      hardwareNote_(new QLabel),
      canBox_(new QWidget),
      byDuration_(new QRadioButton(tr("Duration"))),
      byCycles_(new QRadioButton(tr("Gait cycles"))),
      duration_(number(0.1, limits::kMaxDurationS, 20, 1, tr(" s"), "sessionDuration")),
      cycles_(new QSpinBox),
      speed_(number(0, limits::kMaxWalkingSpeedMps, 0.5, 2, tr(" m/s"), "sessionSpeed")),
      support_(number(0, limits::kMaxBodyWeightSupportPct, 30, 0, tr(" %"), "sessionSupport")),
      friction_(number(0, limits::kMaxFriction, SimConfig{}.friction, 2, QString(), "sessionFriction")),
      fMaxHip_(number(0, limits::kMaxForceLimitN, kFMaxHipN, 0, tr(" N"), "sessionFMaxHip")),
      fMaxKnee_(number(0, limits::kMaxForceLimitN, kFMaxKneeN, 0, tr(" N"), "sessionFMaxKnee")),
      fMin_(number(0, limits::kMaxForceLimitN, kFMinN, 0, tr(" N"), "sessionFMin")),
      threshold_(number(0, limits::kMaxForceLimitN, kForceSafetyThresholdN, 0, tr(" N"), "sessionThreshold")),
      seed_(new QSpinBox),
      notes_(new QPlainTextEdit),
      start_(new QPushButton(tr("Start session"))) {
  setObjectName(QStringLiteral("newSessionScreen"));
  general_->setObjectName(QStringLiteral("newSessionMessage"));
  general_->setStyleSheet(QStringLiteral("color: #b00020; font-weight: bold;"));
  general_->setWordWrap(true);
  general_->hide();
  patient_->setObjectName(QStringLiteral("sessionPatient"));
  protocol_->setObjectName(QStringLiteral("sessionProtocol"));
  controller_->setObjectName(QStringLiteral("sessionController"));
  for (const std::string& name : context_.launcher.controllerNames()) {
    controller_->addItem(QString::fromStdString(name), QString::fromStdString(name));
  }
  simulation_->setObjectName(QStringLiteral("modeSimulation"));
  hardware_->setObjectName(QStringLiteral("modeHardware"));
  simulation_->setChecked(true);
  auto* modeGroup = new QButtonGroup(this);
  modeGroup->addButton(simulation_);
  modeGroup->addButton(hardware_);
  canPlugin_->setObjectName(QStringLiteral("canPlugin"));
  canPlugin_->setEditable(true);
  canPlugin_->addItems({QStringLiteral("socketcan"), QStringLiteral("virtualcan")});
  canPlugin_->setCurrentText(context_.settings.canPlugin());
  canInterface_->setObjectName(QStringLiteral("canInterface"));
  canInterface_->setText(context_.settings.canInterface());
  // a connection saved in Settings applies to the next session planned here
  connect(&context_.settings, &UiSettings::canConnectionChanged, this,
          [this](const QString& plugin, const QString& interface) {
            canPlugin_->setCurrentText(plugin);
            canInterface_->setText(interface);
          });
  hardwareNote_->setObjectName(QStringLiteral("hardwareNote"));
  hardwareNote_->setWordWrap(true);
  hardwareNote_->setStyleSheet(QStringLiteral("color: #b00020;"));
  byDuration_->setObjectName(QStringLiteral("lengthByDuration"));
  byCycles_->setObjectName(QStringLiteral("lengthByCycles"));
  byDuration_->setChecked(true);
  auto* lengthGroup = new QButtonGroup(this);
  lengthGroup->addButton(byDuration_);
  lengthGroup->addButton(byCycles_);
  cycles_->setObjectName(QStringLiteral("sessionCycles"));
  cycles_->setRange(1, limits::kMaxGaitCycles);
  cycles_->setValue(10);
  cycles_->setSuffix(tr(" cycles"));
  seed_->setObjectName(QStringLiteral("sessionSeed"));
  seed_->setRange(0, 1 << 30);
  seed_->setValue(1);
  notes_->setObjectName(QStringLiteral("sessionNotes"));
  notes_->setMaximumHeight(60);
  start_->setObjectName(QStringLiteral("startSession"));
  start_->setMinimumHeight(44);
  QFont f = start_->font();
  f.setBold(true);
  f.setPointSizeF(f.pointSizeF() * 1.2);
  start_->setFont(f);
  auto* editProtocol = new QPushButton(tr("Edit protocol…"));
  editProtocol->setObjectName(QStringLiteral("editProtocol"));

  auto* canForm = new QFormLayout(canBox_);
  canForm->setContentsMargins(0, 0, 0, 0);
  canForm->addRow(tr("CAN plugin"), canPlugin_);
  canForm->addRow(tr("CAN interface"), canInterface_);
  auto* modeBox = new QWidget;
  auto* modeLayout = new QVBoxLayout(modeBox);
  modeLayout->setContentsMargins(0, 0, 0, 0);
  modeLayout->addWidget(simulation_);
  modeLayout->addWidget(hardware_);
  modeLayout->addWidget(canBox_);
  modeLayout->addWidget(hardwareNote_);
  auto* protocolRow = new QWidget;
  auto* protocolLayout = new QHBoxLayout(protocolRow);
  protocolLayout->setContentsMargins(0, 0, 0, 0);
  protocolLayout->addWidget(protocol_, 1);
  protocolLayout->addWidget(editProtocol);
  auto* durationRow = new QWidget;
  auto* durationLayout = new QHBoxLayout(durationRow);
  durationLayout->setContentsMargins(0, 0, 0, 0);
  durationLayout->addWidget(byDuration_);
  durationLayout->addWidget(duration_);
  durationLayout->addSpacing(16);
  durationLayout->addWidget(byCycles_);
  durationLayout->addWidget(cycles_);
  durationLayout->addStretch(1);

  auto* who = new QGroupBox(tr("Who and what"));
  auto* whoForm = new QFormLayout(who);
  whoForm->addRow(tr("Patient"), messages_.wrap(QStringLiteral("patient_id"), patient_));
  whoForm->addRow(tr("Protocol"), messages_.wrap(QStringLiteral("protocol_id"), protocolRow));
  whoForm->addRow(tr("Controller"), messages_.wrap(QStringLiteral("controller"), controller_));
  whoForm->addRow(tr("Mode"), messages_.wrap(QStringLiteral("mode"), modeBox));

  auto* how = new QGroupBox(tr("Session parameters"));
  auto* howForm = new QFormLayout(how);
  howForm->addRow(tr("Length"), messages_.wrap(QStringLiteral("duration_s"), durationRow));
  howForm->addRow(QString(), messages_.wrap(QStringLiteral("gait_cycles"), new QWidget));
  howForm->addRow(tr("Walking speed"), messages_.wrap(QStringLiteral("walking_speed_mps"), speed_));
  howForm->addRow(QString(), note(tr("In simulation the reference gait sets the pace (about 1 m/s); "
                                     "the speed is recorded with the session.")));
  howForm->addRow(tr("Body-weight support"),
                  messages_.wrap(QStringLiteral("body_weight_support_pct"), support_));
  howForm->addRow(QString(), note(tr("Simulation: a harness lifts this share of the weight at the "
                                     "pelvis (at most 50 %).")));
  howForm->addRow(tr("Ground friction"), messages_.wrap(QStringLiteral("friction"), friction_));
  howForm->addRow(tr("f_max hip"), messages_.wrap(QStringLiteral("f_max_hip_n"), fMaxHip_));
  howForm->addRow(tr("f_max knee"), messages_.wrap(QStringLiteral("f_max_knee_n"), fMaxKnee_));
  howForm->addRow(tr("f_min"), messages_.wrap(QStringLiteral("f_min_n"), fMin_));
  howForm->addRow(tr("Safety threshold"),
                  messages_.wrap(QStringLiteral("safety_threshold_n"), threshold_));
  howForm->addRow(QString(), note(tr("Above this strap force the session records a safety warning. "
                                     "The exoskeleton holds its joints only above %1 N: a hold in "
                                     "the middle of a step stops the walk while the strap still pulls.")
                                      .arg(SafetyLimits{}.force_hold_n, 0, 'f', 0)));
  howForm->addRow(tr("Random seed"), messages_.wrap(QStringLiteral("seed"), seed_));
  howForm->addRow(tr("Notes"), notes_);

  auto* content = new QWidget;
  auto* columns = new QHBoxLayout(content);
  columns->addWidget(who, 1);
  columns->addWidget(how, 1);
  auto* scroll = new QScrollArea;
  scroll->setWidget(content);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  auto* layout = new QVBoxLayout(this);
  auto* heading = new QLabel(tr("New session"));
  QFont hf = heading->font();
  hf.setBold(true);
  hf.setPointSizeF(hf.pointSizeF() * 1.3);
  heading->setFont(hf);
  layout->addWidget(heading);
  layout->addWidget(general_);
  layout->addWidget(scroll, 1);
  layout->addWidget(start_);

  connect(simulation_, &QRadioButton::toggled, this, &NewSessionScreen::updateModeWidgets);
  connect(byDuration_, &QRadioButton::toggled, this, &NewSessionScreen::updateModeWidgets);
  connect(start_, &QPushButton::clicked, this, &NewSessionScreen::start);
  connect(editProtocol, &QPushButton::clicked, this,
          [this] { emit editProtocolRequested(protocol_->currentData().toLongLong()); });
  refresh();
  updateModeWidgets();
}

void NewSessionScreen::setGeneralMessage(const QString& message) {
  general_->setText(message);
  general_->setVisible(!message.isEmpty());
}

void NewSessionScreen::refresh() {
  const qint64 patient = patient_->currentData().toLongLong();
  const qint64 protocol = protocol_->currentData().toLongLong();
  patient_->clear();
  protocol_->clear();
  patient_->addItem(tr("no patient (simulation study)"), QVariant::fromValue<qint64>(0));
  protocol_->addItem(tr("none (no perturbations)"), QVariant::fromValue<qint64>(0));
  try {
    for (const Patient& p : PatientRepository(context_.db).List()) {
      patient_->addItem(QStringLiteral("%1 — %2").arg(QString::fromStdString(p.code), QString::fromStdString(p.name)),
                        QVariant::fromValue<qint64>(p.id));
    }
    for (const ProtocolRecord& p : ProtocolRepository(context_.db).List()) {
      protocol_->addItem(QString::fromStdString(p.name), QVariant::fromValue<qint64>(p.id));
    }
  } catch (const std::exception& e) {
    showError(this, tr("Reading patients and protocols"), e);
  }
  if (patient != 0 || patient_->count() < 2) {
    selectPatient(patient);
  } else {
    patient_->setCurrentIndex(1);  // the first patient rather than none
  }
  selectProtocol(protocol);
}

void NewSessionScreen::selectPatient(int64_t id) {
  const int i = patient_->findData(QVariant::fromValue<qint64>(id));
  if (i >= 0) patient_->setCurrentIndex(i);
}

void NewSessionScreen::selectProtocol(int64_t id) {
  const int i = protocol_->findData(QVariant::fromValue<qint64>(id));
  if (i >= 0) protocol_->setCurrentIndex(i);
}

void NewSessionScreen::setSessionRunning(bool running) {
  running_ = running;
  if (starting_) return;
  start_->setEnabled(!running);
  start_->setText(running ? tr("A session is running (see Live session)") : tr("Start session"));
}

void NewSessionScreen::updateModeWidgets() {
  const bool hw = hardware_->isChecked();
  canBox_->setEnabled(hw);
  const std::string reason = context_.launcher.hardwareUnavailableReason();
  hardwareNote_->setText(hw && !reason.empty() ? QString::fromStdString(reason) : QString());
  hardwareNote_->setVisible(hw && !reason.empty());
  duration_->setEnabled(byDuration_->isChecked());
  cycles_->setEnabled(!byDuration_->isChecked());
}

std::optional<SessionRequest> NewSessionScreen::validate() {
  messages_.clear();
  setGeneralMessage(QString());
  SessionRequest r;
  r.who = context_.who.toStdString();
  const qint64 patient = patient_->currentData().toLongLong();
  const qint64 protocol = protocol_->currentData().toLongLong();
  if (patient > 0) r.plan.patient_id = patient;
  if (protocol > 0) r.plan.protocol_id = protocol;
  r.plan.notes = notes_->toPlainText().toStdString();
  SessionParams& p = r.plan.params;
  p.controller = controller_->currentData().toString().toStdString();
  p.mode = hardware_->isChecked() ? SessionMode::kHardware : SessionMode::kSimulation;
  if (byDuration_->isChecked()) {
    p.duration_s = duration_->value();
  } else {
    p.gait_cycles = cycles_->value();
  }
  p.walking_speed_mps = speed_->value();
  p.body_weight_support_pct = support_->value();
  p.friction = friction_->value();
  p.f_max_hip_n = fMaxHip_->value();
  p.f_max_knee_n = fMaxKnee_->value();
  p.f_min_n = fMin_->value();
  p.safety_threshold_n = threshold_->value();
  p.seed = static_cast<uint64_t>(seed_->value());
  r.can_plugin = canPlugin_->currentText().trimmed().toStdString();
  r.can_interface = canInterface_->text().trimmed().toStdString();
  try {
    ValidateSessionParams(p);
  } catch (const ValidationError& e) {
    const QString field = QString::fromStdString(e.field());
    if (!messages_.show(field, QString::fromUtf8(e.what()))) setGeneralMessage(QString::fromUtf8(e.what()));
    return std::nullopt;
  }
  if (p.mode == SessionMode::kSimulation && p.body_weight_support_pct > kMaxSimulatedSupportPct) {
    messages_.show(QStringLiteral("body_weight_support_pct"),
                   tr("The simulated harness carries at most %1 % of the body weight.").arg(kMaxSimulatedSupportPct));
    return std::nullopt;
  }
  if (p.mode == SessionMode::kHardware) {
    const std::string reason = context_.launcher.hardwareUnavailableReason();
    if (!reason.empty()) {
      messages_.show(QStringLiteral("mode"), QString::fromStdString(reason));
      return std::nullopt;
    }
    if (r.can_interface.empty()) {
      messages_.show(QStringLiteral("mode"), tr("Enter the CAN interface the exoskeleton is connected to."));
      return std::nullopt;
    }
  }
  return r;
}

bool NewSessionScreen::start() {
  if (running_ || starting_) {
    setGeneralMessage(tr("A session is already running. Stop it on the Live session screen first."));
    return false;
  }
  std::optional<SessionRequest> request = validate();
  if (!request) return false;
  // planning, loading the controller and (on the exoskeleton) connecting to the drives take
  // from a fraction of a second to several seconds: off the UI thread
  starting_ = true;
  start_->setEnabled(false);
  start_->setText(request->plan.params.mode == SessionMode::kHardware
                      ? tr("Connecting to the exoskeleton…")
                      : tr("Starting the session…"));
  auto session = std::make_shared<std::unique_ptr<LiveSession>>();
  SessionLauncher& launcher = context_.launcher;
  const SessionRequest r = *request;
  auto work = [&launcher, r, session](TaskControl& control) {
    control.setProgress(-1);
    *session = launcher.start(r);
  };
  auto done = [this, r, session](const TaskOutcome& outcome) {
    starting_ = false;
    setSessionRunning(running_);
    if (!outcome.ok || !*session) {
      setGeneralMessage(outcome.ok ? tr("The session did not start.") : outcome.error);
      return;
    }
    if (sink_) sink_(std::move(*session), r);
  };
  runTask(context_.tasks, tr("Starting the session"), work, done, /*cancellable=*/false);
  return true;
}

}  // namespace exo::ui
