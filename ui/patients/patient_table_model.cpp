#include "ui/patients/patient_table_model.h"

namespace exo::ui {

PatientTableModel::PatientTableModel(QObject* parent) : QAbstractTableModel(parent) {}

void PatientTableModel::setPatients(std::vector<Patient> patients) {
  beginResetModel();
  patients_ = std::move(patients);
  endResetModel();
}

int PatientTableModel::rowOf(int64_t id) const {
  for (std::size_t i = 0; i < patients_.size(); ++i) {
    if (patients_[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

int PatientTableModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(patients_.size());
}

int PatientTableModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : kColumnCount;
}

QVariant PatientTableModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) return {};
  const Patient& p = patients_[static_cast<std::size_t>(index.row())];
  if (role == kIdRole) return QVariant::fromValue<qint64>(p.id);
  if (role != Qt::DisplayRole && role != Qt::ToolTipRole) return {};
  switch (index.column()) {
    case kCode: return QString::fromStdString(p.code);
    case kName: return QString::fromStdString(p.name);
    case kBirthYear: return p.birth_year;
    case kDiagnosis: return QString::fromStdString(p.diagnosis);
    default: return {};
  }
}

QVariant PatientTableModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
  switch (section) {
    case kCode: return tr("Code");
    case kName: return tr("Name");
    case kBirthYear: return tr("Born");
    case kDiagnosis: return tr("Diagnosis");
    default: return {};
  }
}

}  // namespace exo::ui
