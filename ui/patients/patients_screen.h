#pragma once
// Patients screen: searchable list, create and edit with validation, each patient's sessions
// and their figures over time (the progress tab).

#include <QWidget>
#include <optional>

#include "ui/ui_context.h"

class QLabel;
class QLineEdit;
class QPushButton;
class QSortFilterProxyModel;
class QTableView;

namespace exo::ui {

class PatientForm;
class PatientTableModel;
class ProgressView;
class SessionHistoryModel;

/// The patient register. Reads and writes through the repositories of the UI thread's
/// connection; keeps no patient data of its own beyond what the list and form show. UI thread.
class PatientsScreen : public QWidget {
  Q_OBJECT
 public:
  explicit PatientsScreen(UiContext& context, QWidget* parent = nullptr);

  /// Rereads the patients and the selected patient's history.
  void refresh();
  /// Selects the patient `id` (shows the form and the history).
  void selectPatient(int64_t id);
  /// Id of the patient shown in the form (0 for a new one).
  std::optional<int64_t> currentPatientId() const;

 signals:
  /// The clinician asked for a new session with the patient shown.
  void newSessionRequested(qint64 patient_id);
  /// The clinician opened a session of the history.
  void sessionOpened(qint64 session_id);
  /// A patient was created or edited.
  void patientsChanged();

 private:
  void onNewPatient();
  void onSave();
  void onRevert();
  void onSelectionChanged();
  void onHistoryActivated(const QModelIndex& index);
  void refreshHistory();
  bool confirmDiscard();

  UiContext& context_;
  PatientTableModel* patients_;
  QSortFilterProxyModel* filter_;
  SessionHistoryModel* history_;
  QLineEdit* search_;
  QTableView* list_;
  PatientForm* form_;
  QPushButton* save_;
  QPushButton* revert_;
  QPushButton* startSession_;
  QLabel* historyTitle_;
  QTableView* historyView_;
  ProgressView* progress_;  ///< the trends of the patient's sessions (issue 20 §3)
  QLabel* status_;
  bool selecting_ = false;
};

}  // namespace exo::ui
