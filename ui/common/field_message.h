#pragma once
// Validation messages shown next to the field they are about (issue: "validation messages next
// to the field").

#include <QHash>
#include <QPointer>
#include <QString>

class QLabel;
class QWidget;

namespace exo::ui {

/// Pairs input widgets with a message label right below each. The form owns the widgets; this
/// object only remembers them by field name (the database's field names: "height_m", ...).
/// UI thread.
class FieldMessages {
 public:
  /// Returns a container holding `field` and a hidden message label below it; put the container
  /// into the form layout. The label is named "message_<name>" (tests find it by that name).
  QWidget* wrap(const QString& name, QWidget* field);
  /// Shows `message` under field `name` and marks the field; false if no such field.
  bool show(const QString& name, const QString& message);
  /// Hides every message.
  void clear();
  /// The message shown under `name` ("" when none).
  QString message(const QString& name) const;
  /// True when any message is shown.
  bool any() const;
  /// The input widget registered as `name`, or null.
  QWidget* field(const QString& name) const;

 private:
  struct Entry {
    QPointer<QWidget> field;
    QPointer<QLabel> label;
  };
  QHash<QString, Entry> entries_;
};

}  // namespace exo::ui
