#pragma once
// A list of stored sessions with their key metrics: a patient's history (Patients screen), the
// session picker of the review and the trial report's selection.

#include <QAbstractTableModel>
#include <QSet>
#include <vector>

#include "ui/common/session_summary.h"
#include "ui/common/units.h"

namespace exo::ui {

/// Rows of SessionSummary; optionally checkable (trial report). UI thread.
class SessionHistoryModel : public QAbstractTableModel {
  Q_OBJECT
 public:
  enum Column {
    kStarted, kPatient, kController, kMode, kProtocol, kResult, kDuration, kSupport,
    kTracking, kPeakForce, kColumnCount
  };
  /// Role returning the session id (qint64).
  static constexpr int kIdRole = Qt::UserRole + 1;

  explicit SessionHistoryModel(QObject* parent = nullptr);
  void setSessions(std::vector<SessionSummary> sessions);
  const std::vector<SessionSummary>& sessions() const { return sessions_; }
  /// Unit of the tracking-error column.
  void setAngleUnit(AngleUnit unit);
  /// Shows a check box in the first column.
  void setCheckable(bool checkable);
  /// Ids of the checked sessions, in row order.
  std::vector<int64_t> checkedIds() const;
  void setChecked(int64_t id, bool checked);
  /// Row of session `id`, or -1.
  int rowOf(int64_t id) const;

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  bool setData(const QModelIndex& index, const QVariant& value, int role) override;
  Qt::ItemFlags flags(const QModelIndex& index) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role) const override;

 private:
  std::vector<SessionSummary> sessions_;
  AngleUnit unit_ = AngleUnit::kDegrees;
  bool checkable_ = false;
  QSet<qint64> checked_;
};

/// Mean of the four joints' tracking errors (rad), if stored.
std::optional<double> meanTrackingError(const SessionSummary& s);

/// "2026-12-13 19:33" from an ISO-8601 UTC timestamp, in local time.
QString displayTime(const std::string& iso_utc);

}  // namespace exo::ui
