#pragma once
// Trial report screen: choose sessions, see the controllers compared, export PDF and CSV; run a
// batch of trials.

#include <QWidget>
#include <memory>

#include "ui/trial/trial_comparison.h"
#include "ui/trial/trial_runs.h"
#include "ui/ui_context.h"

class QComboBox;
class QLabel;
class QListWidget;
class QPushButton;
class QSpinBox;
class QTableView;
class QTableWidget;

namespace exo::ui {

class SessionHistoryModel;

/// The comparison is built and exported off the UI thread (TaskRunner). UI thread.
class TrialReportScreen : public QWidget {
  Q_OBJECT
 public:
  explicit TrialReportScreen(UiContext& context, QWidget* parent = nullptr);

  /// Rereads the sessions, keeping the ticks.
  void refresh();
  /// Ticks session `id`.
  void setChecked(int64_t id, bool checked);
  /// Builds the comparison of the ticked sessions (in the background).
  void compare();
  /// Exports the last comparison (building it first if the ticks changed) to `path`; the
  /// dialogs of the buttons call these.
  void exportPdf(const QString& path);
  void exportCsv(const QString& path);
  /// The last comparison shown (null before the first).
  std::shared_ptr<const TrialReport> report() const { return report_; }
  /// Runs a batch of simulated trials in the background; the stored sessions are ticked.
  void runBatch(const TrialPlan& plan);
  /// The last status line ("PDF written to …", or what failed).
  QString statusText() const;

 signals:
  /// A comparison is shown.
  void compared();
  /// An export ended: `ok` false when it failed (statusText() says why).
  void exported(bool ok, const QString& path);
  /// A batch of trials stored new sessions.
  void trialsStored();

 private:
  void onRunTrials();
  void showTable();
  void runExport(const QString& path, bool pdf);
  std::vector<int64_t> checkedIds() const;

  UiContext& context_;
  SessionHistoryModel* sessions_;
  QTableView* sessionView_;
  QTableWidget* table_;
  QLabel* status_;
  QLabel* notes_;
  QPushButton* compare_;
  QPushButton* exportPdf_;
  QPushButton* exportCsv_;
  QComboBox* batchProtocol_;
  QListWidget* batchControllers_;
  QSpinBox* batchTrials_;
  QSpinBox* batchCycles_;
  QPushButton* runTrials_;
  std::shared_ptr<const TrialReport> report_;
};

}  // namespace exo::ui
