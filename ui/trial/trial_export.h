#pragma once
// Writers of a ComparisonTable (used when the full report of ui/report is not in the build) and
// the comparison from the metrics stored with each session.

#include <QString>
#include <vector>

#include "ui/common/session_summary.h"
#include "ui/trial/trial_comparison.h"

namespace exo::ui {

/// Controller-by-controller comparison of the stored metrics of `sessions`. Any thread.
ComparisonTable tableFromStoredMetrics(const std::vector<SessionSummary>& sessions, AngleUnit unit);

/// Writes `table` as a one-document PDF (title, sources, the table, the sessions) to `path`.
/// Any thread with a QGuiApplication alive. Throws std::runtime_error naming the file.
void writeTablePdf(const ComparisonTable& table, const QString& title, const QStringList& sources,
                   const QString& path);
/// Writes `table` as CSV (section, measure, unit, then mean/sd/n per controller... as text
/// cells "mean ± sd (n)"). Throws std::runtime_error naming the file.
void writeTableCsv(const ComparisonTable& table, const QString& path);

}  // namespace exo::ui
