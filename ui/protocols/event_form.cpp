#include "ui/protocols/event_form.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QSpinBox>
#include <cmath>

#include "core/gait/joints.h"
#include "database/validation.h"
#include "ui/protocols/protocol_event_model.h"

namespace exo::ui {
namespace {

constexpr std::array<const char*, 5> kSegmentKeys = {"right_thigh", "left_thigh", "right_shank",
                                                     "left_shank", "pelvis"};

QDoubleSpinBox* spin(double min, double max, int decimals, const QString& suffix, const char* name) {
  auto* s = new QDoubleSpinBox;
  s->setRange(min, max);
  s->setDecimals(decimals);
  s->setSuffix(suffix);
  s->setObjectName(QString::fromLatin1(name));
  return s;
}

QWidget* hbox(std::initializer_list<QWidget*> widgets) {
  auto* w = new QWidget;
  auto* l = new QHBoxLayout(w);
  l->setContentsMargins(0, 0, 0, 0);
  for (QWidget* x : widgets) l->addWidget(x);
  l->addStretch(1);
  return w;
}

}  // namespace

EventForm::EventForm(QWidget* parent)
    : QWidget(parent),
      general_(new QLabel),
      kind_(new QComboBox),
      trigger_(new QComboBox),
      value_(spin(0, limits::kMaxTriggerTimeS, 3, QString(), "eventTriggerValue")),
      valueLabel_(new QLabel),
      randomTime_(new QCheckBox(tr("random time up to"))),
      valueMax_(spin(0, limits::kMaxTriggerTimeS, 3, tr(" s"), "eventTriggerValueMax")),
      cycle_(new QSpinBox),
      joint_(new QComboBox),
      rising_(new QComboBox),
      magnitude_(spin(0, limits::kMaxPerturbationN, 1, tr(" N"), "eventMagnitude")),
      randomMagnitude_(new QCheckBox(tr("random up to"))),
      magnitudeMax_(spin(0, limits::kMaxPerturbationN, 1, tr(" N"), "eventMagnitudeMax")),
      directionPreset_(new QComboBox),
      duration_(spin(0, 600, 2, tr(" s"), "eventDuration")),
      untilReleased_(new QCheckBox(tr("until released"))) {
  general_->setObjectName(QStringLiteral("eventFormMessage"));
  general_->setStyleSheet(QStringLiteral("color: #b00020;"));
  general_->setWordWrap(true);
  general_->hide();
  kind_->setObjectName(QStringLiteral("eventKind"));
  kind_->addItem(tr("interaction force (strap model, §5.2)"), QStringLiteral("interaction"));
  kind_->addItem(tr("push (constant force)"), QStringLiteral("push"));
  trigger_->setObjectName(QStringLiteral("eventTrigger"));
  trigger_->addItem(tr("at a session time"), QStringLiteral("time"));
  trigger_->addItem(tr("at a gait phase"), QStringLiteral("phase"));
  trigger_->addItem(tr("when a joint angle crosses a value"), QStringLiteral("joint_angle"));
  randomTime_->setObjectName(QStringLiteral("eventRandomTime"));
  cycle_->setObjectName(QStringLiteral("eventCycle"));
  cycle_->setRange(1, limits::kMaxGaitCycles);
  cycle_->setPrefix(tr("cycle "));
  joint_->setObjectName(QStringLiteral("eventJoint"));
  joint_->addItem(tr("right hip"), QStringLiteral("right_hip"));
  joint_->addItem(tr("left hip"), QStringLiteral("left_hip"));
  joint_->addItem(tr("right knee"), QStringLiteral("right_knee"));
  joint_->addItem(tr("left knee"), QStringLiteral("left_knee"));
  rising_->setObjectName(QStringLiteral("eventRising"));
  rising_->addItem(tr("flexion rising to"), true);
  rising_->addItem(tr("flexion falling to"), false);
  randomMagnitude_->setObjectName(QStringLiteral("eventRandomMagnitude"));
  directionPreset_->setObjectName(QStringLiteral("eventDirectionPreset"));
  directionPreset_->addItem(tr("custom"));
  directionPreset_->addItem(tr("down"));
  directionPreset_->addItem(tr("backward"));
  directionPreset_->addItem(tr("forward"));
  directionPreset_->addItem(tr("to the left"));
  directionPreset_->addItem(tr("to the right"));
  const char* axisNames[] = {"eventDirectionX", "eventDirectionY", "eventDirectionZ"};
  const QString axisPrefix[] = {tr("x "), tr("y "), tr("z ")};
  for (int i = 0; i < 3; ++i) {
    direction_[i] = spin(-1, 1, 3, QString(), axisNames[i]);
    direction_[i]->setPrefix(axisPrefix[i]);
    direction_[i]->setSingleStep(0.1);
  }
  untilReleased_->setObjectName(QStringLiteral("eventUntilReleased"));
  for (std::size_t i = 0; i < kSegmentKeys.size(); ++i) {
    segments_[i] = new QCheckBox(segmentText(kSegmentKeys[i]));
    segments_[i]->setObjectName(QStringLiteral("eventSegment_") + QString::fromLatin1(kSegmentKeys[i]));
  }

  timeRow_ = hbox({randomTime_, valueMax_});
  cycleRow_ = hbox({cycle_});
  jointRow_ = hbox({joint_, rising_});
  auto* segmentBox = new QWidget;
  auto* segmentLayout = new QHBoxLayout(segmentBox);
  segmentLayout->setContentsMargins(0, 0, 0, 0);
  for (QCheckBox* c : segments_) segmentLayout->addWidget(c);
  segmentLayout->addStretch(1);
  durationRow_ = hbox({duration_, untilReleased_});

  auto* form = new QFormLayout(this);
  form_ = form;
  form->addRow(general_);
  form->addRow(tr("Kind"), messages_.wrap(QStringLiteral("kind"), kind_));
  form->addRow(tr("Trigger"), messages_.wrap(QStringLiteral("trigger_kind"), trigger_));
  form->addRow(tr("Joint"), messages_.wrap(QStringLiteral("trigger_joint"), jointRow_));
  form->addRow(tr("Gait cycle"), messages_.wrap(QStringLiteral("trigger_cycle"), cycleRow_));
  form->addRow(valueLabel_, messages_.wrap(QStringLiteral("trigger_value"), value_));
  form->addRow(QString(), messages_.wrap(QStringLiteral("trigger_value_max"), timeRow_));
  form->addRow(tr("Segment"), messages_.wrap(QStringLiteral("segment"), segmentBox));
  form->addRow(tr("Magnitude"), messages_.wrap(QStringLiteral("magnitude_n"), magnitude_));
  form->addRow(QString(), messages_.wrap(QStringLiteral("magnitude_max_n"), hbox({randomMagnitude_, magnitudeMax_})));
  form->addRow(tr("Direction"), messages_.wrap(QStringLiteral("direction"),
                                               hbox({directionPreset_, direction_[0], direction_[1], direction_[2]})));
  form->addRow(tr("Duration"), messages_.wrap(QStringLiteral("duration_s"), durationRow_));

  auto changed = [this] {
    if (loading_) return;
    updateVisibility();
    emit edited();
  };
  connect(kind_, &QComboBox::currentIndexChanged, this, changed);
  connect(trigger_, &QComboBox::currentIndexChanged, this, changed);
  connect(joint_, &QComboBox::currentIndexChanged, this, changed);
  connect(rising_, &QComboBox::currentIndexChanged, this, changed);
  connect(cycle_, &QSpinBox::valueChanged, this, changed);
  for (QDoubleSpinBox* s : {value_, valueMax_, magnitude_, magnitudeMax_, duration_}) {
    connect(s, &QDoubleSpinBox::valueChanged, this, changed);
  }
  for (QDoubleSpinBox* s : direction_) {
    connect(s, &QDoubleSpinBox::valueChanged, this, [this, changed] {
      if (!loading_) directionPreset_->setCurrentIndex(0);
      changed();
    });
  }
  for (QCheckBox* c : {randomTime_, randomMagnitude_, untilReleased_}) {
    connect(c, &QCheckBox::toggled, this, changed);
  }
  for (QCheckBox* c : segments_) connect(c, &QCheckBox::toggled, this, changed);
  connect(directionPreset_, &QComboBox::activated, this, &EventForm::onDirectionPreset);

  setRow(ProtocolEventRow{});
}

void EventForm::setGeneralMessage(const QString& message) {
  general_->setText(message);
  general_->setVisible(!message.isEmpty());
}

void EventForm::setAngleUnit(AngleUnit unit) {
  const ProtocolEventRow r = row();
  unit_ = unit;
  setRow(r);
}

void EventForm::onDirectionPreset(int index) {
  static const double kPresets[][3] = {{0, 0, -1}, {-1, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  if (index <= 0 || index > 5) return;
  loading_ = true;
  for (int i = 0; i < 3; ++i) direction_[i]->setValue(kPresets[index - 1][i]);
  loading_ = false;
  emit edited();
}

void EventForm::updateVisibility() {
  const QString t = trigger_->currentData().toString();
  const bool time = t == QStringLiteral("time");
  const bool phase = t == QStringLiteral("phase");
  const bool joint = t == QStringLiteral("joint_angle");
  form_->setRowVisible(timeRow_->parentWidget(), time);
  form_->setRowVisible(cycleRow_->parentWidget(), phase);
  form_->setRowVisible(jointRow_->parentWidget(), joint);
  valueMax_->setEnabled(randomTime_->isChecked());
  magnitudeMax_->setEnabled(randomMagnitude_->isChecked());
  const bool push = kind_->currentData().toString() == QStringLiteral("push");
  form_->setRowVisible(durationRow_->parentWidget(), push);
  duration_->setEnabled(!untilReleased_->isChecked());
  if (time) {
    valueLabel_->setText(tr("Time"));
    value_->setRange(0, limits::kMaxTriggerTimeS);
    value_->setDecimals(2);
    value_->setSuffix(tr(" s"));
    value_->setSingleStep(0.1);
  } else if (phase) {
    valueLabel_->setText(tr("Phase"));
    value_->setRange(0, 1);  // 1 itself is refused with a message: the phase is in [0, 1)
    value_->setDecimals(3);
    value_->setSuffix(QString());
    value_->setSingleStep(0.05);
  } else {
    valueLabel_->setText(tr("Flexion angle"));
    const double max = displayAngle(limits::kMaxJointTriggerRad, unit_);
    value_->setRange(-max, max);
    value_->setDecimals(unit_ == AngleUnit::kDegrees ? 1 : 3);
    value_->setSuffix(QLatin1Char(' ') + angleSuffix(unit_));
    value_->setSingleStep(unit_ == AngleUnit::kDegrees ? 1 : 0.01);
  }
}

void EventForm::setRow(const ProtocolEventRow& r) {
  loading_ = true;
  kind_->setCurrentIndex(std::max(0, kind_->findData(QString::fromStdString(r.kind))));
  trigger_->setCurrentIndex(std::max(0, trigger_->findData(QString::fromStdString(r.trigger_kind))));
  updateVisibility();  // sets the value's range for the trigger before the value
  value_->setValue(r.trigger_kind == "joint_angle" ? displayAngle(r.trigger_value, unit_) : r.trigger_value);
  randomTime_->setChecked(r.trigger_value_max.has_value());
  valueMax_->setValue(r.trigger_value_max.value_or(r.trigger_value));
  cycle_->setValue(r.trigger_cycle + 1);
  joint_->setCurrentIndex(std::max(0, joint_->findData(QString::fromStdString(r.trigger_joint))));
  rising_->setCurrentIndex(r.trigger_rising ? 0 : 1);
  const QStringList segs = QString::fromStdString(r.segment).split(QLatin1Char('|'));
  for (std::size_t i = 0; i < kSegmentKeys.size(); ++i) {
    segments_[i]->setChecked(segs.contains(QString::fromLatin1(kSegmentKeys[i])));
  }
  magnitude_->setValue(r.magnitude_n);
  randomMagnitude_->setChecked(r.magnitude_max_n.has_value());
  magnitudeMax_->setValue(r.magnitude_max_n.value_or(r.magnitude_n));
  for (int i = 0; i < 3; ++i) direction_[i]->setValue(r.direction[i]);
  directionPreset_->setCurrentIndex(0);
  untilReleased_->setChecked(r.duration_s < 0);
  duration_->setValue(r.duration_s < 0 ? 0.5 : r.duration_s);
  updateVisibility();
  loading_ = false;
  messages_.clear();
  setGeneralMessage(QString());
}

ProtocolEventRow EventForm::row() const {
  ProtocolEventRow r;
  r.kind = kind_->currentData().toString().toStdString();
  r.trigger_kind = trigger_->currentData().toString().toStdString();
  if (r.trigger_kind == "joint_angle") {
    r.trigger_value = angleFromDisplay(value_->value(), unit_);
    r.trigger_joint = joint_->currentData().toString().toStdString();
    r.trigger_rising = rising_->currentData().toBool();
  } else {
    r.trigger_value = value_->value();
  }
  if (r.trigger_kind == "time" && randomTime_->isChecked()) r.trigger_value_max = valueMax_->value();
  if (r.trigger_kind == "phase") r.trigger_cycle = cycle_->value() - 1;
  r.segment.clear();
  for (std::size_t i = 0; i < kSegmentKeys.size(); ++i) {
    if (!segments_[i]->isChecked()) continue;
    if (!r.segment.empty()) r.segment += '|';
    r.segment += kSegmentKeys[i];
  }
  r.magnitude_n = magnitude_->value();
  if (randomMagnitude_->isChecked()) r.magnitude_max_n = magnitudeMax_->value();
  for (int i = 0; i < 3; ++i) r.direction[i] = direction_[i]->value();
  // an interaction lasts until the wearer settles (core/sim); its duration is not used
  r.duration_s = r.kind == "push" ? (untilReleased_->isChecked() ? -1.0 : duration_->value()) : 0.2;
  return r;
}

}  // namespace exo::ui
