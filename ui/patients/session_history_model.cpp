#include "ui/patients/session_history_model.h"

#include <QBrush>
#include <QColor>
#include <QDateTime>
#include <string>

#include "core/gait/joints.h"

namespace exo::ui {

std::optional<double> meanTrackingError(const SessionSummary& s) {
  double sum = 0;
  for (std::string_view key : kExoJointKeys) {
    auto v = s.metric(std::string("tracking_error_") + std::string(key));
    if (!v) return std::nullopt;
    sum += *v;
  }
  return sum / static_cast<double>(kExoJointKeys.size());
}

QString displayTime(const std::string& iso_utc) {
  if (iso_utc.empty()) return {};
  QDateTime t = QDateTime::fromString(QString::fromStdString(iso_utc), Qt::ISODateWithMs);
  if (!t.isValid()) return QString::fromStdString(iso_utc);
  return t.toLocalTime().toString(QStringLiteral("yyyy-MM-dd HH:mm:ss"));
}

SessionHistoryModel::SessionHistoryModel(QObject* parent) : QAbstractTableModel(parent) {}

void SessionHistoryModel::setSessions(std::vector<SessionSummary> sessions) {
  beginResetModel();
  sessions_ = std::move(sessions);
  QSet<qint64> keep;
  for (const SessionSummary& s : sessions_) {
    if (checked_.contains(s.record.id)) keep.insert(s.record.id);
  }
  checked_ = keep;
  endResetModel();
}

void SessionHistoryModel::setAngleUnit(AngleUnit unit) {
  unit_ = unit;
  if (!sessions_.empty()) {
    emit dataChanged(index(0, kTracking), index(rowCount() - 1, kTracking));
  }
  emit headerDataChanged(Qt::Horizontal, kTracking, kTracking);
}

void SessionHistoryModel::setCheckable(bool checkable) {
  beginResetModel();
  checkable_ = checkable;
  endResetModel();
}

std::vector<int64_t> SessionHistoryModel::checkedIds() const {
  std::vector<int64_t> ids;
  for (const SessionSummary& s : sessions_) {
    if (checked_.contains(s.record.id)) ids.push_back(s.record.id);
  }
  return ids;
}

void SessionHistoryModel::setChecked(int64_t id, bool checked) {
  const int row = rowOf(id);
  if (row < 0) return;
  if (checked) {
    checked_.insert(id);
  } else {
    checked_.remove(id);
  }
  emit dataChanged(index(row, 0), index(row, 0), {Qt::CheckStateRole});
}

int SessionHistoryModel::rowOf(int64_t id) const {
  for (std::size_t i = 0; i < sessions_.size(); ++i) {
    if (sessions_[i].record.id == id) return static_cast<int>(i);
  }
  return -1;
}

int SessionHistoryModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(sessions_.size());
}

int SessionHistoryModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : kColumnCount;
}

QVariant SessionHistoryModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) return {};
  const SessionSummary& s = sessions_[static_cast<std::size_t>(index.row())];
  const SessionRecord& r = s.record;
  if (role == kIdRole) return QVariant::fromValue<qint64>(r.id);
  if (role == Qt::CheckStateRole && checkable_ && index.column() == 0) {
    return checked_.contains(r.id) ? Qt::Checked : Qt::Unchecked;
  }
  if (role == Qt::ForegroundRole && index.column() == kResult) {
    switch (s.end) {
      case SessionEnd::kFallen:
      case SessionEnd::kEmergencyStopped:
      case SessionEnd::kFault:
      case SessionEnd::kInterrupted: return QBrush(QColor(0xb0, 0x00, 0x20));
      case SessionEnd::kCompleted: return QBrush(QColor(0x1b, 0x5e, 0x20));
      default: return {};
    }
  }
  if (role == Qt::TextAlignmentRole && index.column() >= kDuration) {
    return QVariant::fromValue(Qt::AlignRight | Qt::AlignVCenter);
  }
  if (role != Qt::DisplayRole) return {};
  auto number = [](std::optional<double> v, int decimals) -> QVariant {
    return v ? QVariant(QString::number(*v, 'f', decimals)) : QVariant(QStringLiteral("–"));
  };
  switch (index.column()) {
    case kStarted: return displayTime(r.started_at.empty() ? r.planned_at : r.started_at);
    case kPatient: return s.patient_code;
    case kController: return QString::fromStdString(r.params.controller);
    case kMode:
      return r.params.mode == SessionMode::kHardware ? tr("exoskeleton") : tr("simulation");
    case kProtocol: return s.protocol_name.isEmpty() ? tr("none") : s.protocol_name;
    case kResult: return sessionEndText(s.end);
    case kDuration: return number(s.metric("duration"), 2);
    case kSupport: return number(s.metric("support_pct_100"), 1);
    case kTracking: {
      auto e = meanTrackingError(s);
      if (e) e = displayAngle(*e, unit_);
      return number(e, unit_ == AngleUnit::kDegrees ? 2 : 4);
    }
    case kPeakForce: return number(s.metric("peak_force"), 1);
    default: return {};
  }
}

bool SessionHistoryModel::setData(const QModelIndex& index, const QVariant& value, int role) {
  if (!checkable_ || role != Qt::CheckStateRole || index.column() != 0) return false;
  setChecked(sessions_.at(static_cast<std::size_t>(index.row())).record.id,
             value.toInt() == Qt::Checked);
  return true;
}

Qt::ItemFlags SessionHistoryModel::flags(const QModelIndex& index) const {
  Qt::ItemFlags f = QAbstractTableModel::flags(index);
  if (checkable_ && index.column() == 0) f |= Qt::ItemIsUserCheckable;
  return f;
}

QVariant SessionHistoryModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
  switch (section) {
    case kStarted: return tr("Started");
    case kPatient: return tr("Patient");
    case kController: return tr("Controller");
    case kMode: return tr("Mode");
    case kProtocol: return tr("Protocol");
    case kResult: return tr("Result");
    case kDuration: return tr("Duration (s)");
    case kSupport: return tr("CoP (foot pressure) in support (%)");
    case kTracking: return tr("Mean tracking error (%1)").arg(angleSuffix(unit_));
    case kPeakForce: return tr("Peak force (N)");
    default: return {};
  }
}

}  // namespace exo::ui
