#include "ui/protocols/protocol_editor.h"

#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QLineEdit>
#include <QFormLayout>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QTableView>
#include <QVBoxLayout>
#include <cmath>

#include "core/sim/protocol.h"
#include "database/database_error.h"
#include "database/protocol_repository.h"
#include "database/validation.h"
#include "ui/common/user_message.h"
#include "ui/protocols/event_form.h"
#include "ui/protocols/protocol_event_model.h"
#include "ui/records/protocol_rows.h"
#include "ui/settings/ui_settings.h"

namespace exo::ui {
namespace {

// the spin boxes hold 3 decimals: a direction typed there is normalised before it is checked
ProtocolEventRow normalised(ProtocolEventRow r) {
  const double n = std::sqrt(r.direction[0] * r.direction[0] + r.direction[1] * r.direction[1] +
                             r.direction[2] * r.direction[2]);
  if (n > 1e-9) {
    for (double& d : r.direction) d /= n;
  }
  return r;
}

ProtocolEventRow defaultEvent() {
  ProtocolEventRow r;
  r.kind = "interaction";
  r.trigger_kind = "time";
  r.trigger_value = 2.0;
  r.segment = "right_thigh";
  r.magnitude_n = 40;
  r.direction = {0, 0, -1};
  r.duration_s = 0.2;
  return r;
}

}  // namespace

ProtocolEditor::ProtocolEditor(UiContext& context, QWidget* parent)
    : QWidget(parent),
      context_(context),
      heading_(new QLabel),
      general_(new QLabel),
      name_(new QLineEdit),
      description_(new QPlainTextEdit),
      source_(new QLineEdit),
      events_(new ProtocolEventModel(this)),
      eventView_(new QTableView),
      form_(new EventForm),
      remove_(new QPushButton(tr("Remove"))),
      duplicate_(new QPushButton(tr("Duplicate"))),
      up_(new QPushButton(tr("Move up"))),
      down_(new QPushButton(tr("Move down"))),
      save_(new QPushButton(tr("&Save protocol"))),
      saveAsNew_(new QPushButton(tr("Save as &new protocol"))) {
  setObjectName(QStringLiteral("protocolEditor"));
  QFont f = heading_->font();
  f.setPointSizeF(f.pointSizeF() * 1.2);
  f.setBold(true);
  heading_->setFont(f);
  general_->setObjectName(QStringLiteral("protocolMessage"));
  general_->setStyleSheet(QStringLiteral("color: #b00020;"));
  general_->setWordWrap(true);
  general_->hide();
  name_->setObjectName(QStringLiteral("protocolName"));
  description_->setObjectName(QStringLiteral("protocolDescription"));
  description_->setMaximumHeight(70);
  source_->setObjectName(QStringLiteral("protocolSource"));
  source_->setPlaceholderText(tr("where the protocol comes from, e.g. a paper section"));
  eventView_->setObjectName(QStringLiteral("protocolEvents"));
  eventView_->setModel(events_);
  eventView_->setSelectionBehavior(QAbstractItemView::SelectRows);
  eventView_->setSelectionMode(QAbstractItemView::SingleSelection);
  eventView_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  eventView_->verticalHeader()->hide();
  eventView_->horizontalHeader()->setStretchLastSection(true);
  eventView_->setMinimumHeight(120);
  auto* add = new QPushButton(tr("&Add event"));
  add->setObjectName(QStringLiteral("addEvent"));
  remove_->setObjectName(QStringLiteral("removeEvent"));
  duplicate_->setObjectName(QStringLiteral("duplicateEvent"));
  save_->setObjectName(QStringLiteral("saveProtocol"));
  saveAsNew_->setObjectName(QStringLiteral("saveProtocolAsNew"));
  events_->setAngleUnit(context_.settings.angleUnit());
  form_->setAngleUnit(context_.settings.angleUnit());

  auto* head = new QFormLayout;
  head->addRow(tr("Name *"), messages_.wrap(QStringLiteral("name"), name_));
  head->addRow(tr("Description"), messages_.wrap(QStringLiteral("description"), description_));
  head->addRow(tr("Source"), source_);
  auto* eventButtons = new QHBoxLayout;
  for (QPushButton* b : {add, duplicate_, remove_, up_, down_}) eventButtons->addWidget(b);
  eventButtons->addStretch(1);
  auto* formBox = new QGroupBox(tr("Selected event"));
  auto* formLayout = new QVBoxLayout(formBox);
  formLayout->addWidget(form_);
  auto* saveButtons = new QHBoxLayout;
  saveButtons->addStretch(1);
  saveButtons->addWidget(saveAsNew_);
  saveButtons->addWidget(save_);

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(heading_);
  layout->addWidget(general_);
  layout->addLayout(head);
  layout->addWidget(new QLabel(tr("Perturbation events")));
  layout->addWidget(eventView_, 1);
  layout->addLayout(eventButtons);
  layout->addWidget(formBox);
  layout->addLayout(saveButtons);

  connect(eventView_->selectionModel(), &QItemSelectionModel::currentRowChanged, this,
          &ProtocolEditor::onEventSelected);
  connect(form_, &EventForm::edited, this, &ProtocolEditor::onEventEdited);
  connect(add, &QPushButton::clicked, this, &ProtocolEditor::onAddEvent);
  connect(duplicate_, &QPushButton::clicked, this, &ProtocolEditor::onDuplicateEvent);
  connect(remove_, &QPushButton::clicked, this, &ProtocolEditor::onRemoveEvent);
  connect(up_, &QPushButton::clicked, this, [this] { onMoveEvent(-1); });
  connect(down_, &QPushButton::clicked, this, [this] { onMoveEvent(+1); });
  connect(save_, &QPushButton::clicked, this, [this] { save(false); });
  connect(saveAsNew_, &QPushButton::clicked, this, [this] { save(true); });
  connect(name_, &QLineEdit::textEdited, this, &ProtocolEditor::markModified);
  connect(source_, &QLineEdit::textEdited, this, &ProtocolEditor::markModified);
  connect(description_, &QPlainTextEdit::textChanged, this, &ProtocolEditor::markModified);
  connect(&context_.settings, &UiSettings::angleUnitChanged, this, [this](AngleUnit unit) {
    events_->setAngleUnit(unit);
    form_->setAngleUnit(unit);
  });

  setProtocol(ProtocolRecord{});
}

void ProtocolEditor::markModified() {
  if (!loading_) modified_ = true;
}

QString ProtocolEditor::generalMessage() const { return general_->isHidden() ? QString() : general_->text(); }

void ProtocolEditor::setGeneralMessage(const QString& message) {
  general_->setText(message);
  general_->setVisible(!message.isEmpty());
}

void ProtocolEditor::setProtocol(const ProtocolRecord& p) {
  loading_ = true;
  id_ = p.id;
  heading_->setText(p.id == 0 ? tr("New protocol") : tr("Protocol: %1").arg(QString::fromStdString(p.name)));
  name_->setText(QString::fromStdString(p.name));
  description_->setPlainText(QString::fromStdString(p.description));
  source_->clear();
  if (!p.json.empty()) {
    try {
      source_->setText(QString::fromStdString(Protocol::FromJson(p.json).source));
    } catch (const std::exception&) {
      // an unreadable stored JSON shows up when the protocol is saved or used
    }
  }
  events_->setRows(p.events);
  messages_.clear();
  setGeneralMessage(QString());
  loading_ = false;
  modified_ = false;
  saveAsNew_->setEnabled(p.id != 0);
  selectEvent(events_->rowCount() > 0 ? 0 : -1);
  onEventSelected();
}

int ProtocolEditor::currentRow() const {
  const QModelIndex i = eventView_->selectionModel()->currentIndex();
  return i.isValid() ? i.row() : -1;
}

void ProtocolEditor::selectEvent(int row) {
  if (row < 0 || row >= events_->rowCount()) {
    eventView_->selectionModel()->clearCurrentIndex();
    eventView_->clearSelection();
    return;
  }
  eventView_->selectRow(row);
  eventView_->selectionModel()->setCurrentIndex(events_->index(row, 0),
                                                QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
}

void ProtocolEditor::onEventSelected() {
  const int row = currentRow();
  const bool has = row >= 0;
  form_->setEnabled(has);
  remove_->setEnabled(has);
  duplicate_->setEnabled(has);
  up_->setEnabled(has && row > 0);
  down_->setEnabled(has && row + 1 < events_->rowCount());
  if (has) {
    form_->setRow(events_->row(row));
    validateCurrentEvent();
  }
}

void ProtocolEditor::onEventEdited() {
  const int row = currentRow();
  if (row < 0) return;
  events_->setRow(row, form_->row());
  markModified();
  validateCurrentEvent();
}

void ProtocolEditor::validateCurrentEvent() {
  const int row = currentRow();
  if (row < 0) return;
  form_->messages().clear();
  form_->setGeneralMessage(QString());
  ProtocolRecord one;
  one.name = "event check";
  one.json = "{\"name\": \"event check\"}";  // any text: the JSON is checked by core/sim
  one.events = {normalised(events_->row(row))};
  try {
    ValidateProtocol(one);
    protocolFromRows("event check", "", "", one.events);
  } catch (const ValidationError& e) {
    const EventField f = splitEventField(e.field());
    // the database's message names "events[0]": say which event of this protocol it is
    QString text = QString::fromUtf8(e.what()).replace(QStringLiteral("events[0]"),
                                                       tr("event %1").arg(row + 1));
    if (!form_->messages().show(QString::fromStdString(f.field), text)) form_->setGeneralMessage(text);
  } catch (const std::exception& e) {
    form_->setGeneralMessage(QString::fromUtf8(e.what()));
  }
}

void ProtocolEditor::onAddEvent() {
  ProtocolEventRow r = currentRow() >= 0 ? events_->row(currentRow()) : defaultEvent();
  if (currentRow() >= 0 && r.trigger_kind == "time") r.trigger_value += 1.0;
  const int at = events_->insertRow(currentRow() + 1, currentRow() >= 0 ? r : defaultEvent());
  markModified();
  selectEvent(at);
}

void ProtocolEditor::onDuplicateEvent() {
  if (currentRow() < 0) return;
  const int at = events_->insertRow(currentRow() + 1, events_->row(currentRow()));
  markModified();
  selectEvent(at);
}

void ProtocolEditor::onRemoveEvent() {
  const int row = currentRow();
  if (row < 0) return;
  events_->removeRowAt(row);
  markModified();
  selectEvent(std::min(row, events_->rowCount() - 1));
  onEventSelected();
}

void ProtocolEditor::onMoveEvent(int delta) {
  const int row = currentRow();
  if (row < 0) return;
  events_->swapRows(row, row + delta);
  markModified();
  selectEvent(row + delta);
}

std::optional<ProtocolRecord> ProtocolEditor::validate() {
  messages_.clear();
  form_->messages().clear();
  form_->setGeneralMessage(QString());
  setGeneralMessage(QString());
  std::vector<ProtocolEventRow> rows;
  for (const ProtocolEventRow& r : events_->rows()) rows.push_back(normalised(r));
  ProtocolRecord check;
  check.id = id_;
  check.name = name_->text().trimmed().toStdString();
  check.description = description_->toPlainText().trimmed().toStdString();
  check.json = "{\"name\": \"check\", \"events\": []}";
  check.events = rows;
  try {
    if (rows.empty()) {
      throw ValidationError("events", tr("A protocol needs at least one perturbation event; add "
                                         "one with “Add event”.").toStdString());
    }
    ValidateProtocol(check);
    Protocol p = protocolFromRows(check.name, check.description,
                                  source_->text().trimmed().toStdString(), rows);
    ProtocolRecord record = protocolRecord(p);
    record.id = id_;
    return record;
  } catch (const ValidationError& e) {
    const EventField f = splitEventField(e.field());
    const QString text = QString::fromUtf8(e.what());
    if (f.index >= 0) {
      selectEvent(f.index);
      onEventSelected();
      if (!form_->messages().show(QString::fromStdString(f.field), text)) form_->setGeneralMessage(text);
      setGeneralMessage(tr("Event %1 needs a correction (see below).").arg(f.index + 1));
    } else if (!messages_.show(QString::fromStdString(f.field), text)) {
      setGeneralMessage(text);
    }
  } catch (const std::exception& e) {
    setGeneralMessage(QString::fromUtf8(e.what()));
  }
  return std::nullopt;
}

std::optional<int64_t> ProtocolEditor::save(bool as_new) {
  std::optional<ProtocolRecord> record = validate();
  if (!record) return std::nullopt;
  try {
    ProtocolRepository repo(context_.db);
    const std::string who = context_.who.toStdString();
    int64_t id = record->id;
    if (as_new || id == 0) {
      if (as_new && repo.FindByName(record->name)) {
        messages_.show(QStringLiteral("name"), tr("A protocol named “%1” exists already: give the "
                                                  "new protocol another name.")
                                                   .arg(QString::fromStdString(record->name)));
        return std::nullopt;
      }
      record->id = 0;
      id = repo.Add(*record, who);
    } else {
      repo.Update(*record, who);
    }
    setProtocol(repo.Get(id));
    emit saved(id);
    return id;
  } catch (const ValidationError& e) {
    const EventField f = splitEventField(e.field());
    if (!messages_.show(QString::fromStdString(f.field), QString::fromUtf8(e.what()))) {
      setGeneralMessage(QString::fromUtf8(e.what()));
    }
  } catch (const DatabaseError& e) {
    if (id_ != 0) {
      setGeneralMessage(tr("This protocol could not be changed: %1\nA protocol used by a session "
                           "that has run is part of that clinical record. Use “Save as new "
                           "protocol” with another name.")
                            .arg(QString::fromUtf8(e.what())));
    } else {
      showError(this, tr("Saving the protocol"), e);
    }
  } catch (const std::exception& e) {
    showError(this, tr("Saving the protocol"), e);
  }
  return std::nullopt;
}

}  // namespace exo::ui
