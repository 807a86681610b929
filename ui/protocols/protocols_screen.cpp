#include "ui/protocols/protocols_screen.h"

#include <QFile>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QMessageBox>
#include <QPushButton>
#include <QScrollArea>
#include <QSplitter>
#include <QVBoxLayout>

#include "core/sim/protocol.h"
#include "database/protocol_repository.h"
#include "ui/common/user_message.h"
#include "ui/protocols/protocol_editor.h"
#include "ui/records/protocol_rows.h"

namespace exo::ui {

ProtocolsScreen::ProtocolsScreen(UiContext& context, QWidget* parent)
    : QWidget(parent),
      context_(context),
      list_(new QListWidget),
      editor_(new ProtocolEditor(context)),
      delete_(new QPushButton(tr("Delete"))) {
  setObjectName(QStringLiteral("protocolsScreen"));
  list_->setObjectName(QStringLiteral("protocolList"));
  auto* create = new QPushButton(tr("New protocol"));
  create->setObjectName(QStringLiteral("newProtocol"));
  auto* import = new QPushButton(tr("Import JSON…"));
  auto* exportButton = new QPushButton(tr("Export JSON…"));
  delete_->setObjectName(QStringLiteral("deleteProtocol"));

  auto* left = new QWidget;
  auto* leftLayout = new QVBoxLayout(left);
  leftLayout->addWidget(new QLabel(tr("Stored protocols")));
  leftLayout->addWidget(list_, 1);
  auto* row1 = new QHBoxLayout;
  row1->addWidget(create);
  row1->addWidget(delete_);
  auto* row2 = new QHBoxLayout;
  row2->addWidget(import);
  row2->addWidget(exportButton);
  leftLayout->addLayout(row1);
  leftLayout->addLayout(row2);

  auto* scroll = new QScrollArea;
  scroll->setWidget(editor_);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  auto* split = new QSplitter;
  split->addWidget(left);
  split->addWidget(scroll);
  split->setStretchFactor(0, 1);
  split->setStretchFactor(1, 3);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(split);

  connect(list_, &QListWidget::currentRowChanged, this, &ProtocolsScreen::onCurrentChanged);
  connect(create, &QPushButton::clicked, this, &ProtocolsScreen::onNew);
  connect(delete_, &QPushButton::clicked, this, &ProtocolsScreen::onDelete);
  connect(import, &QPushButton::clicked, this, &ProtocolsScreen::onImport);
  connect(exportButton, &QPushButton::clicked, this, &ProtocolsScreen::onExport);
  connect(editor_, &ProtocolEditor::saved, this, [this](qint64 id) {
    refresh();
    selectProtocol(id);
    emit protocolsChanged();
  });
  refresh();
  if (list_->count() > 0) list_->setCurrentRow(0);
}

void ProtocolsScreen::refresh() {
  const int64_t current = editor_->protocolId();
  loading_ = true;
  list_->clear();
  try {
    for (const ProtocolRecord& p : ProtocolRepository(context_.db).List()) {
      auto* item = new QListWidgetItem(
          tr("%1 (%n event(s))", nullptr, static_cast<int>(p.events.size())).arg(QString::fromStdString(p.name)));
      item->setData(Qt::UserRole, QVariant::fromValue<qint64>(p.id));
      item->setToolTip(QString::fromStdString(p.description));
      list_->addItem(item);
      if (p.id == current) list_->setCurrentItem(item);
    }
  } catch (const std::exception& e) {
    showError(this, tr("Reading the protocols"), e);
  }
  loading_ = false;
  delete_->setEnabled(list_->currentItem() != nullptr);
}

void ProtocolsScreen::selectProtocol(int64_t id) {
  for (int i = 0; i < list_->count(); ++i) {
    if (list_->item(i)->data(Qt::UserRole).toLongLong() == id) {
      list_->setCurrentRow(i);
      return;
    }
  }
}

void ProtocolsScreen::onCurrentChanged() {
  delete_->setEnabled(list_->currentItem() != nullptr);
  if (loading_ || !list_->currentItem()) return;
  const int64_t id = list_->currentItem()->data(Qt::UserRole).toLongLong();
  if (id == editor_->protocolId()) return;
  if (editor_->isModified() &&
      QMessageBox::question(this, tr("Unsaved changes"),
                            tr("The protocol being edited has unsaved changes. Discard them?"),
                            QMessageBox::Discard | QMessageBox::Cancel,
                            QMessageBox::Cancel) != QMessageBox::Discard) {
    loading_ = true;
    selectProtocol(editor_->protocolId());
    loading_ = false;
    return;
  }
  try {
    editor_->setProtocol(ProtocolRepository(context_.db).Get(id));
  } catch (const std::exception& e) {
    showError(this, tr("Reading the protocol"), e);
  }
}

void ProtocolsScreen::onNew() {
  loading_ = true;
  list_->clearSelection();
  list_->setCurrentRow(-1);
  loading_ = false;
  ProtocolRecord p;
  ProtocolEventRow e;
  e.kind = "interaction";
  e.trigger_value = 2.0;
  e.magnitude_n = 40;
  p.events = {e};
  editor_->setProtocol(p);
}

void ProtocolsScreen::onDelete() {
  if (!list_->currentItem()) return;
  const int64_t id = list_->currentItem()->data(Qt::UserRole).toLongLong();
  if (QMessageBox::question(this, tr("Delete protocol"),
                            tr("Delete the protocol “%1”? Protocols used by sessions cannot be deleted.")
                                .arg(list_->currentItem()->text())) != QMessageBox::Yes) {
    return;
  }
  try {
    ProtocolRepository(context_.db).Remove(id, context_.who.toStdString());
    editor_->setProtocol(ProtocolRecord{});
    refresh();
    if (list_->count() > 0) list_->setCurrentRow(0);
    emit protocolsChanged();
  } catch (const std::exception& e) {
    showError(this, tr("Deleting the protocol"), e);
  }
}

void ProtocolsScreen::onImport() {
  const QString file = QFileDialog::getOpenFileName(this, tr("Import a protocol"), QString(),
                                                    tr("Protocol files (*.json)"));
  if (file.isEmpty()) return;
  try {
    ProtocolRecord r = protocolRecord(Protocol::Load(file.toStdString()));
    loading_ = true;
    list_->setCurrentRow(-1);
    loading_ = false;
    editor_->setProtocol(r);  // id 0: stored as a new protocol by Save
  } catch (const std::exception& e) {
    showError(this, tr("Importing the protocol"), e);
  }
}

void ProtocolsScreen::onExport() {
  const auto record = editor_->validate();
  if (!record) return;
  const QString file = QFileDialog::getSaveFileName(this, tr("Export the protocol"),
                                                    QString::fromStdString(record->name) + QStringLiteral(".json"),
                                                    tr("Protocol files (*.json)"));
  if (file.isEmpty()) return;
  QFile out(file);
  if (!out.open(QIODevice::WriteOnly | QIODevice::Truncate) ||
      out.write(QByteArray::fromStdString(record->json)) < 0) {
    QMessageBox::warning(this, tr("Export the protocol"),
                         tr("Could not write %1: %2. Choose another folder.").arg(file, out.errorString()));
  }
}

}  // namespace exo::ui
