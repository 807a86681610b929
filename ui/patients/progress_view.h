#pragma once
// The patient's progress on the patients screen (issue 20 §3): the trend plots of
// ui/report/patient_progress.h — the same ones `report progress --pdf` draws — one point per
// session by date, the controller marked by colour. UI thread.

#include <QWidget>

#include "ui/report/patient_progress.h"

namespace exo::ui {

/// Paints the progress it was given; keeps no database connection.
class ProgressView : public QWidget {
  Q_OBJECT
 public:
  explicit ProgressView(QWidget* parent = nullptr);

  /// Shows `progress` (an empty one: a note that there is nothing to plot yet).
  void setProgress(report::PatientProgress progress);
  const report::PatientProgress& progress() const { return progress_; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  report::PatientProgress progress_;
};

}  // namespace exo::ui
