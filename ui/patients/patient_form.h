#pragma once
// The patient's file as a form (Patients screen: create and edit with validation).

#include <QWidget>

#include "database/records.h"
#include "ui/common/field_message.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QSpinBox;

namespace exo::ui {

/// Edits one Patient. The widgets hold the values being typed; the record is built on demand
/// and validated by the database's rules (validation.h), so the form and the repository agree
/// on every range. UI thread.
class PatientForm : public QWidget {
  Q_OBJECT
 public:
  explicit PatientForm(QWidget* parent = nullptr);

  /// Shows `patient` (id 0: a new patient) and clears the messages.
  void setPatient(const Patient& patient);
  /// The record as typed (id of the patient shown, 0 for a new one).
  Patient patient() const;
  /// Validates what is typed; shows the first problem next to its field and returns false.
  bool validate();
  /// Shows `message` next to the field named `field` ("height_m", ...) or, if the form has no
  /// such field, above the form.
  void showFieldMessage(const QString& field, const QString& message);
  /// Messages currently shown.
  const FieldMessages& messages() const { return messages_; }
  /// True when the fields differ from the record shown last.
  bool isModified() const;

 signals:
  /// A field was edited.
  void edited();

 private:
  int64_t id_ = 0;
  Patient shown_;
  FieldMessages messages_;
  QLabel* heading_;
  QLabel* general_;
  QLineEdit* code_;
  QLineEdit* name_;
  QSpinBox* birthYear_;
  QComboBox* sex_;
  QDoubleSpinBox* height_;
  QDoubleSpinBox* weight_;
  QDoubleSpinBox* thigh_;
  QDoubleSpinBox* shank_;
  QLineEdit* diagnosis_;
  QComboBox* side_;
  QPlainTextEdit* notes_;
};

}  // namespace exo::ui
