#pragma once
// The events of the protocol being edited, as a table (Protocols screen).

#include <QAbstractTableModel>
#include <vector>

#include "database/records.h"
#include "ui/common/units.h"

namespace exo::ui {

/// Rows being edited (not yet stored): trigger, segment, kind, magnitude, direction, duration.
/// The editor writes each edit into its row; Save stores them all. UI thread.
class ProtocolEventModel : public QAbstractTableModel {
  Q_OBJECT
 public:
  enum Column { kNumber, kTrigger, kSegment, kKind, kMagnitude, kDirection, kDuration, kColumnCount };

  explicit ProtocolEventModel(QObject* parent = nullptr);
  void setRows(std::vector<ProtocolEventRow> rows);
  const std::vector<ProtocolEventRow>& rows() const { return rows_; }
  const ProtocolEventRow& row(int i) const { return rows_.at(static_cast<std::size_t>(i)); }
  void setRow(int i, const ProtocolEventRow& row);
  /// Inserts `row` at `i` (clamped to the end) and returns its index.
  int insertRow(int i, const ProtocolEventRow& row);
  void removeRowAt(int i);
  /// Swaps rows i and j.
  void swapRows(int i, int j);
  void setAngleUnit(AngleUnit unit);

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role) const override;

  /// One-line description of a row's trigger ("at 2.0 s", "cycle 2, phase 0.30", ...).
  static QString triggerText(const ProtocolEventRow& row, AngleUnit unit);

 private:
  std::vector<ProtocolEventRow> rows_;
  AngleUnit unit_ = AngleUnit::kDegrees;
};

/// Translated name of a segment key ("right_thigh" -> "right thigh").
QString segmentText(const std::string& key);

}  // namespace exo::ui
