#include "ui/common/field_message.h"

#include <QLabel>
#include <QVBoxLayout>
#include <QWidget>

namespace exo::ui {

QWidget* FieldMessages::wrap(const QString& name, QWidget* field) {
  auto* box = new QWidget;
  auto* layout = new QVBoxLayout(box);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(1);
  layout->addWidget(field);
  auto* label = new QLabel(box);
  label->setObjectName(QStringLiteral("message_") + name);
  label->setWordWrap(true);
  label->setStyleSheet(QStringLiteral("color: #b00020;"));
  label->hide();
  layout->addWidget(label);
  entries_.insert(name, Entry{field, label});
  return box;
}

bool FieldMessages::show(const QString& name, const QString& message) {
  auto it = entries_.find(name);
  if (it == entries_.end() || !it->label) return false;
  it->label->setText(message);
  it->label->show();
  if (it->field) it->field->setStyleSheet(QStringLiteral("border: 1px solid #b00020;"));
  return true;
}

void FieldMessages::clear() {
  for (Entry& e : entries_) {
    if (e.label) {
      e.label->clear();
      e.label->hide();
    }
    if (e.field) e.field->setStyleSheet(QString());
  }
}

QString FieldMessages::message(const QString& name) const {
  auto it = entries_.find(name);
  return it != entries_.end() && it->label && !it->label->isHidden() ? it->label->text()
                                                                      : QString();
}

bool FieldMessages::any() const {
  for (const Entry& e : entries_) {
    if (e.label && !e.label->isHidden()) return true;
  }
  return false;
}

QWidget* FieldMessages::field(const QString& name) const {
  auto it = entries_.find(name);
  return it != entries_.end() ? it->field.data() : nullptr;
}

}  // namespace exo::ui
