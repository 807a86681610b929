#include "ui/patients/patient_form.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QSpinBox>
#include <QVBoxLayout>

#include "database/database_error.h"
#include "database/validation.h"

namespace exo::ui {
namespace {

QDoubleSpinBox* lengthBox(double min, double max, const QString& suffix, int decimals) {
  auto* box = new QDoubleSpinBox;
  box->setRange(min, max);
  box->setDecimals(decimals);
  box->setSuffix(suffix);
  box->setSingleStep(decimals >= 2 ? 0.01 : 0.5);
  box->setKeyboardTracking(true);
  return box;
}

}  // namespace

PatientForm::PatientForm(QWidget* parent)
    : QWidget(parent),
      heading_(new QLabel(this)),
      general_(new QLabel(this)),
      code_(new QLineEdit),
      name_(new QLineEdit),
      birthYear_(new QSpinBox),
      sex_(new QComboBox),
      height_(lengthBox(0, limits::kMaxHeightM, tr(" m"), 2)),
      weight_(lengthBox(0, limits::kMaxWeightKg, tr(" kg"), 1)),
      thigh_(lengthBox(0, limits::kMaxSegmentLengthM, tr(" m"), 2)),
      shank_(lengthBox(0, limits::kMaxSegmentLengthM, tr(" m"), 2)),
      diagnosis_(new QLineEdit),
      side_(new QComboBox),
      notes_(new QPlainTextEdit) {
  code_->setObjectName(QStringLiteral("patientCode"));
  code_->setMaxLength(static_cast<int>(limits::kMaxCodeLength));
  code_->setPlaceholderText(tr("clinic code, e.g. P-0042"));
  name_->setObjectName(QStringLiteral("patientName"));
  name_->setPlaceholderText(tr("may stay empty for pseudonymised studies"));
  birthYear_->setObjectName(QStringLiteral("patientBirthYear"));
  birthYear_->setRange(limits::kMinBirthYear, CurrentUtcYear());
  sex_->setObjectName(QStringLiteral("patientSex"));
  sex_->addItem(tr("not stated"), static_cast<int>(Sex::kUnspecified));
  sex_->addItem(tr("female"), static_cast<int>(Sex::kFemale));
  sex_->addItem(tr("male"), static_cast<int>(Sex::kMale));
  sex_->addItem(tr("other"), static_cast<int>(Sex::kOther));
  height_->setObjectName(QStringLiteral("patientHeight"));
  weight_->setObjectName(QStringLiteral("patientWeight"));
  thigh_->setObjectName(QStringLiteral("patientThigh"));
  thigh_->setSpecialValueText(tr("not measured"));
  shank_->setObjectName(QStringLiteral("patientShank"));
  shank_->setSpecialValueText(tr("not measured"));
  diagnosis_->setObjectName(QStringLiteral("patientDiagnosis"));
  side_->setObjectName(QStringLiteral("patientSide"));
  side_->addItem(tr("none"), static_cast<int>(AffectedSide::kNone));
  side_->addItem(tr("left"), static_cast<int>(AffectedSide::kLeft));
  side_->addItem(tr("right"), static_cast<int>(AffectedSide::kRight));
  side_->addItem(tr("both"), static_cast<int>(AffectedSide::kBoth));
  notes_->setObjectName(QStringLiteral("patientNotes"));
  notes_->setMaximumHeight(80);

  QFont f = heading_->font();
  f.setPointSizeF(f.pointSizeF() * 1.2);
  f.setBold(true);
  heading_->setFont(f);
  general_->setObjectName(QStringLiteral("patientFormMessage"));
  general_->setStyleSheet(QStringLiteral("color: #b00020;"));
  general_->setWordWrap(true);
  general_->hide();

  auto* form = new QFormLayout;
  form->addRow(tr("Code *"), messages_.wrap(QStringLiteral("code"), code_));
  form->addRow(tr("Name"), messages_.wrap(QStringLiteral("name"), name_));
  form->addRow(tr("Year of birth *"), messages_.wrap(QStringLiteral("birth_year"), birthYear_));
  form->addRow(tr("Sex"), messages_.wrap(QStringLiteral("sex"), sex_));
  form->addRow(tr("Height *"), messages_.wrap(QStringLiteral("height_m"), height_));
  form->addRow(tr("Weight *"), messages_.wrap(QStringLiteral("weight_kg"), weight_));
  form->addRow(tr("Thigh length"), messages_.wrap(QStringLiteral("thigh_length_m"), thigh_));
  form->addRow(tr("Shank length"), messages_.wrap(QStringLiteral("shank_length_m"), shank_));
  form->addRow(tr("Diagnosis"), messages_.wrap(QStringLiteral("diagnosis"), diagnosis_));
  form->addRow(tr("Affected side"), messages_.wrap(QStringLiteral("affected_side"), side_));
  form->addRow(tr("Notes"), messages_.wrap(QStringLiteral("notes"), notes_));

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(heading_);
  layout->addWidget(general_);
  layout->addLayout(form);

  auto changed = [this] { emit edited(); };
  for (QLineEdit* e : {code_, name_, diagnosis_}) connect(e, &QLineEdit::textEdited, this, changed);
  connect(birthYear_, &QSpinBox::valueChanged, this, changed);
  for (QDoubleSpinBox* b : {height_, weight_, thigh_, shank_}) {
    connect(b, &QDoubleSpinBox::valueChanged, this, changed);
  }
  connect(sex_, &QComboBox::currentIndexChanged, this, changed);
  connect(side_, &QComboBox::currentIndexChanged, this, changed);
  connect(notes_, &QPlainTextEdit::textChanged, this, changed);

  Patient blank;
  blank.birth_year = 1970;
  blank.height_m = 1.70;
  blank.weight_kg = 70;
  setPatient(blank);
}

void PatientForm::setPatient(const Patient& p) {
  id_ = p.id;
  shown_ = p;
  heading_->setText(p.id == 0 ? tr("New patient") : tr("Patient %1").arg(QString::fromStdString(p.code)));
  code_->setText(QString::fromStdString(p.code));
  name_->setText(QString::fromStdString(p.name));
  birthYear_->setValue(p.birth_year);
  sex_->setCurrentIndex(sex_->findData(static_cast<int>(p.sex)));
  height_->setValue(p.height_m);
  weight_->setValue(p.weight_kg);
  thigh_->setValue(p.thigh_length_m.value_or(0));
  shank_->setValue(p.shank_length_m.value_or(0));
  diagnosis_->setText(QString::fromStdString(p.diagnosis));
  side_->setCurrentIndex(side_->findData(static_cast<int>(p.affected_side)));
  notes_->setPlainText(QString::fromStdString(p.notes));
  messages_.clear();
  general_->hide();
  shown_ = patient();  // what the widgets hold after rounding, for isModified()
}

Patient PatientForm::patient() const {
  Patient p;
  p.id = id_;
  p.code = code_->text().toStdString();
  p.name = name_->text().trimmed().toStdString();
  p.birth_year = birthYear_->value();
  p.sex = static_cast<Sex>(sex_->currentData().toInt());
  p.height_m = height_->value();
  p.weight_kg = weight_->value();
  if (thigh_->value() > 0) p.thigh_length_m = thigh_->value();
  if (shank_->value() > 0) p.shank_length_m = shank_->value();
  p.diagnosis = diagnosis_->text().trimmed().toStdString();
  p.affected_side = static_cast<AffectedSide>(side_->currentData().toInt());
  p.notes = notes_->toPlainText().toStdString();
  return p;
}

bool PatientForm::isModified() const {
  const Patient now = patient();
  return now.code != shown_.code || now.name != shown_.name || now.birth_year != shown_.birth_year ||
         now.sex != shown_.sex || now.height_m != shown_.height_m ||
         now.weight_kg != shown_.weight_kg || now.thigh_length_m != shown_.thigh_length_m ||
         now.shank_length_m != shown_.shank_length_m || now.diagnosis != shown_.diagnosis ||
         now.affected_side != shown_.affected_side || now.notes != shown_.notes;
}

bool PatientForm::validate() {
  messages_.clear();
  general_->hide();
  try {
    ValidatePatient(patient());
    return true;
  } catch (const ValidationError& e) {
    showFieldMessage(QString::fromStdString(e.field()), QString::fromUtf8(e.what()));
    return false;
  }
}

void PatientForm::showFieldMessage(const QString& field, const QString& message) {
  if (!messages_.show(field, message)) {
    general_->setText(message);
    general_->show();
  }
  if (QWidget* w = messages_.field(field)) w->setFocus();
}

}  // namespace exo::ui
