#include "ui/protocols/protocol_event_model.h"

#include <QStringList>
#include <algorithm>

namespace exo::ui {

QString segmentText(const std::string& key) {
  if (key == "right_thigh") return ProtocolEventModel::tr("right thigh");
  if (key == "left_thigh") return ProtocolEventModel::tr("left thigh");
  if (key == "right_shank") return ProtocolEventModel::tr("right shank");
  if (key == "left_shank") return ProtocolEventModel::tr("left shank");
  if (key == "pelvis") return ProtocolEventModel::tr("pelvis");
  return QString::fromStdString(key);
}

ProtocolEventModel::ProtocolEventModel(QObject* parent) : QAbstractTableModel(parent) {}

void ProtocolEventModel::setRows(std::vector<ProtocolEventRow> rows) {
  beginResetModel();
  rows_ = std::move(rows);
  endResetModel();
}

void ProtocolEventModel::setRow(int i, const ProtocolEventRow& row) {
  if (i < 0 || i >= rowCount()) return;
  rows_[static_cast<std::size_t>(i)] = row;
  emit dataChanged(index(i, 0), index(i, kColumnCount - 1));
}

int ProtocolEventModel::insertRow(int i, const ProtocolEventRow& row) {
  i = std::clamp(i, 0, rowCount());
  beginInsertRows({}, i, i);
  rows_.insert(rows_.begin() + i, row);
  endInsertRows();
  emit dataChanged(index(i, kNumber), index(rowCount() - 1, kNumber));
  return i;
}

void ProtocolEventModel::removeRowAt(int i) {
  if (i < 0 || i >= rowCount()) return;
  beginRemoveRows({}, i, i);
  rows_.erase(rows_.begin() + i);
  endRemoveRows();
  if (i < rowCount()) emit dataChanged(index(i, kNumber), index(rowCount() - 1, kNumber));
}

void ProtocolEventModel::swapRows(int i, int j) {
  if (i < 0 || j < 0 || i >= rowCount() || j >= rowCount() || i == j) return;
  std::swap(rows_[static_cast<std::size_t>(i)], rows_[static_cast<std::size_t>(j)]);
  emit dataChanged(index(std::min(i, j), 0), index(std::max(i, j), kColumnCount - 1));
}

void ProtocolEventModel::setAngleUnit(AngleUnit unit) {
  unit_ = unit;
  if (rowCount() > 0) emit dataChanged(index(0, kTrigger), index(rowCount() - 1, kTrigger));
}

int ProtocolEventModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(rows_.size());
}

int ProtocolEventModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : kColumnCount;
}

QString ProtocolEventModel::triggerText(const ProtocolEventRow& r, AngleUnit unit) {
  if (r.trigger_kind == "time") {
    if (r.trigger_value_max) {
      return tr("random time %1–%2 s").arg(r.trigger_value, 0, 'f', 2).arg(*r.trigger_value_max, 0, 'f', 2);
    }
    return tr("at %1 s").arg(r.trigger_value, 0, 'f', 2);
  }
  if (r.trigger_kind == "phase") {
    return tr("cycle %1, phase %2").arg(r.trigger_cycle + 1).arg(r.trigger_value, 0, 'f', 2);
  }
  QString joint = QString::fromStdString(r.trigger_joint).replace(QLatin1Char('_'), QLatin1Char(' '));
  return tr("%1 flexion %2 %3 %4")
      .arg(joint, r.trigger_rising ? tr("rises to") : tr("falls to"))
      .arg(displayAngle(r.trigger_value, unit), 0, 'f', unit == AngleUnit::kDegrees ? 1 : 3)
      .arg(angleSuffix(unit));
}

QVariant ProtocolEventModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount() || role != Qt::DisplayRole) return {};
  const ProtocolEventRow& r = rows_[static_cast<std::size_t>(index.row())];
  switch (index.column()) {
    case kNumber: return index.row() + 1;
    case kTrigger: return triggerText(r, unit_);
    case kSegment: {
      QStringList parts;
      for (const QString& s : QString::fromStdString(r.segment).split(QLatin1Char('|'))) {
        parts << segmentText(s.toStdString());
      }
      return parts.size() > 1 ? tr("one of: %1").arg(parts.join(QStringLiteral(", "))) : parts.value(0);
    }
    case kKind: return r.kind == "interaction" ? tr("interaction (strap)") : tr("push");
    case kMagnitude:
      return r.magnitude_max_n ? tr("%1–%2 N").arg(r.magnitude_n).arg(*r.magnitude_max_n)
                               : tr("%1 N").arg(r.magnitude_n);
    case kDirection:
      return QStringLiteral("(%1, %2, %3)")
          .arg(r.direction[0], 0, 'f', 2)
          .arg(r.direction[1], 0, 'f', 2)
          .arg(r.direction[2], 0, 'f', 2);
    case kDuration:
      if (r.kind == "interaction") return tr("until the wearer settles");
      return r.duration_s < 0 ? tr("until released") : tr("%1 s").arg(r.duration_s, 0, 'f', 2);
    default: return {};
  }
}

QVariant ProtocolEventModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation == Qt::Horizontal && role == Qt::ToolTipRole && section == kDirection) {
    return tr("World frame: x forward (walking direction), y to the left, z up");
  }
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
  switch (section) {
    case kNumber: return tr("#");
    case kTrigger: return tr("Trigger");
    case kSegment: return tr("Segment");
    case kKind: return tr("Kind");
    case kMagnitude: return tr("Magnitude");
    case kDirection: return tr("Direction");
    case kDuration: return tr("Duration");
    default: return {};
  }
}

}  // namespace exo::ui
