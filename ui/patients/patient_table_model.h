#pragma once
// The patient list (Patients screen) as a table model over records read from the database.

#include <QAbstractTableModel>
#include <optional>
#include <vector>

#include "database/records.h"

namespace exo::ui {

/// Read-only rows of patients: code, name, birth year, diagnosis. Holds a copy of what the
/// repository returned (a view of the database, refreshed by the screen). UI thread.
class PatientTableModel : public QAbstractTableModel {
  Q_OBJECT
 public:
  enum Column { kCode, kName, kBirthYear, kDiagnosis, kColumnCount };
  /// Role returning the patient's database id (qint64).
  static constexpr int kIdRole = Qt::UserRole + 1;

  explicit PatientTableModel(QObject* parent = nullptr);
  /// Replaces the rows.
  void setPatients(std::vector<Patient> patients);
  /// Row of the patient with `id`, or -1.
  int rowOf(int64_t id) const;
  /// The patient at `row`.
  const Patient& patientAt(int row) const { return patients_.at(static_cast<std::size_t>(row)); }

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role) const override;

 private:
  std::vector<Patient> patients_;
};

}  // namespace exo::ui
