#pragma once
// The editor of one perturbation event: trigger, segment, kind, magnitude, direction, duration.

#include <QWidget>
#include <array>

#include "database/records.h"
#include "ui/common/field_message.h"
#include "ui/common/units.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;
class QSpinBox;
class QStackedWidget;

namespace exo::ui {

/// Edits one ProtocolEventRow; every edit emits edited() so the editor can store the row and
/// validate it at once. Field names of the messages are ProtocolEventRow's members. UI thread.
class EventForm : public QWidget {
  Q_OBJECT
 public:
  explicit EventForm(QWidget* parent = nullptr);

  void setRow(const ProtocolEventRow& row);
  /// The row as typed (joint-angle thresholds converted back to rad).
  ProtocolEventRow row() const;
  void setAngleUnit(AngleUnit unit);
  FieldMessages& messages() { return messages_; }
  /// Shows a message that belongs to no single field, above the fields ("" hides it).
  void setGeneralMessage(const QString& message);

 signals:
  void edited();

 private:
  void updateVisibility();
  void onDirectionPreset(int index);

  AngleUnit unit_ = AngleUnit::kDegrees;
  bool loading_ = false;
  FieldMessages messages_;
  QFormLayout* form_ = nullptr;
  QLabel* general_;
  QComboBox* kind_;
  QComboBox* trigger_;
  QDoubleSpinBox* value_;
  QLabel* valueLabel_;
  QCheckBox* randomTime_;
  QDoubleSpinBox* valueMax_;
  QSpinBox* cycle_;
  QComboBox* joint_;
  QComboBox* rising_;
  QWidget* timeRow_;
  QWidget* cycleRow_;
  QWidget* jointRow_;
  std::array<QCheckBox*, 5> segments_{};
  QDoubleSpinBox* magnitude_;
  QCheckBox* randomMagnitude_;
  QDoubleSpinBox* magnitudeMax_;
  QComboBox* directionPreset_;
  std::array<QDoubleSpinBox*, 3> direction_{};
  QDoubleSpinBox* duration_;
  QCheckBox* untilReleased_;
  QWidget* durationRow_;
};

}  // namespace exo::ui
