#pragma once
// A patient's progress (issue 20 §3): each of the patient's sessions, by date, with the figures
// the therapist follows over time — Table 11's 100 % and 40 % shares, DTW of the hips and knees,
// peak interaction force and time to below f_min (10 N), distance, speed and falls — as trend
// plots (one point per session, the controller marked by colour), a table and a CSV. Every
// figure is a metric the session stored (core/metrics/metric_values.h): nothing is recomputed
// here, so each keeps its one definition. Shared by `report progress` and the patients screen.

#include <QPainter>
#include <QRectF>
#include <QString>
#include <cstdint>
#include <string>
#include <vector>

#include "database/database.h"
#include "ui/report/plot_painter.h"

namespace exo::report {

/// One trend of the progress: a stored metric, with its title and unit.
struct ProgressMeasure {
  std::string metric;  ///< MetricValue name ("support_pct_100", "dtw_right_hip", ...)
  QString title;       ///< what the plot says ("Table 11: CoP in the 100 % domain")
  QString unit;        ///< "%", "rad", "N", "s", "m", "m/s", "count"
};

/// The progress measures, in the order of the plots, the table and the CSV columns.
const std::vector<ProgressMeasure>& progressMeasures();

/// One session of the patient.
struct ProgressPoint {
  int64_t session_id = 0;
  std::string date;        ///< started_at (planned_at if it never started), ISO-8601 UTC
  double days = 0;         ///< days since the first session's date
  std::string controller;  ///< SessionParams::controller
  std::string status;      ///< database status ("completed", "fell", "aborted", ...)
  std::string protocol;    ///< protocol name, "" without one
  std::vector<double> values;  ///< per progressMeasures() entry; NaN when not stored
};

/// The patient's progress.
struct PatientProgress {
  std::string patient_code;
  std::vector<ProgressPoint> points;  ///< by date, oldest first
  std::vector<std::string> controllers;  ///< in order of first appearance
};

/// The sessions of `patient_id` that ran and stored metrics (planned and running ones are left
/// out), by date. Same thread rules as the Database. Throws DatabaseError.
PatientProgress loadPatientProgress(const Database& db, int64_t patient_id);

/// The plot of measure `index` (one series of dots and a thin line per controller; x: days
/// since the first session).
PlotSpec progressPlot(const PatientProgress& progress, std::size_t index);

/// Draws every measure's plot in a grid of `columns` inside `area` (a widget, a PDF page).
void drawProgressPlots(QPainter& painter, const QRectF& area, const PatientProgress& progress,
                       int columns);

/// CSV: comment lines ('#') on the patient and the measures, then a header
/// "session,date,days,controller,status,protocol,<metric>..." and one row per session.
std::string progressCsv(const PatientProgress& progress);

/// Writes the PDF (the trend plots, then the table of sessions) to `path`. Needs a
/// QGuiApplication; throws std::runtime_error when it cannot be written or there is nothing.
void writeProgressPdf(const PatientProgress& progress, const QString& path);

}  // namespace exo::report
