#pragma once
// What the Trial report screen shows and exports: the sessions chosen, compared controller by
// controller. Built off the UI thread; plain data afterwards.

#include <QString>
#include <QStringList>
#include <memory>
#include <string>
#include <vector>

#include "ui/common/units.h"

namespace exo::ui {

class TaskControl;

/// The comparison as a table: one column per controller, one row per measure, each cell
/// "mean ± sd (n)".
struct ComparisonTable {
  QStringList controllers;
  std::vector<int> trials;  ///< sessions per controller
  struct Row {
    QString section;
    QString measure;
    QString unit;
    std::vector<QString> cells;  ///< one per controller
  };
  std::vector<Row> rows;
  QStringList notes;  ///< where the numbers come from (DTW windows, skipped sessions)
};

/// A trial report over stored sessions. With ui/report (exo::report) in the build, the metrics
/// are recomputed from the samples (the report issue's comparison: Table 11, DTW, tracking,
/// compliance) and the PDF has its plots; without it, the comparison uses the metrics stored
/// with each session and the PDF is the table. Immutable once built; any thread.
class TrialReport {
 public:
  /// Reads sessions `ids` from `db_file` on the calling thread (its own connection) and
  /// compares them. Reports progress to `control`; returns nullptr if cancelled. Throws
  /// std::exception with a readable message (no session chosen, a session without samples).
  static std::shared_ptr<const TrialReport> build(const std::string& db_file,
                                                  const std::vector<int64_t>& ids,
                                                  TaskControl& control);
  ~TrialReport();

  /// The comparison with angles in `unit`.
  ComparisonTable table(AngleUnit unit) const;
  /// Writes the PDF report to `path`. Throws std::runtime_error naming the file.
  void writePdf(const QString& path, AngleUnit unit) const;
  /// Writes the CSV table to `path`. Throws std::runtime_error naming the file.
  void writeCsv(const QString& path, AngleUnit unit) const;
  /// Sessions compared.
  const std::vector<int64_t>& sessionIds() const { return ids_; }

 private:
  struct Impl;
  TrialReport() = default;
  std::vector<int64_t> ids_;
  std::string db_file_;
  std::unique_ptr<Impl> impl_;
};

/// "12.3 ± 1.4 (3)", "12.3 (1)" or "–" (no value).
QString formatStat(double mean, double sd, int n, int decimals);

}  // namespace exo::ui
