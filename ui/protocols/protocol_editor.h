#pragma once
// The protocol editor: name, description and the list of perturbation events, validated as
// they are typed and stored as JSON + rows (Protocols screen).

#include <QWidget>
#include <optional>

#include "database/records.h"
#include "ui/common/field_message.h"
#include "ui/ui_context.h"

class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QPushButton;
class QTableView;

namespace exo::ui {

class EventForm;
class ProtocolEventModel;

/// Edits one protocol. Holds the rows being typed until Save; the stored protocol is the one in
/// the database. UI thread.
class ProtocolEditor : public QWidget {
  Q_OBJECT
 public:
  explicit ProtocolEditor(UiContext& context, QWidget* parent = nullptr);

  /// Shows `protocol` (id 0: a new one) and clears the messages.
  void setProtocol(const ProtocolRecord& protocol);
  /// Validates everything; on the first problem selects its event, shows the message next to
  /// the field and returns nullopt. Else the record to store (JSON + rows).
  std::optional<ProtocolRecord> validate();
  /// Stores the protocol (a new one when `as_new` or id 0). Returns the id, or nullopt with the
  /// reason shown.
  std::optional<int64_t> save(bool as_new = false);
  /// Id of the stored protocol shown (0 if new).
  int64_t protocolId() const { return id_; }
  bool isModified() const { return modified_; }
  /// Messages next to the protocol's own fields ("name", "description").
  const FieldMessages& messages() const { return messages_; }
  /// The event form (its messages are next to the event fields).
  EventForm* eventForm() const { return form_; }
  /// The message above the editor (errors that belong to no field) or "".
  QString generalMessage() const;
  /// Selects event `row`.
  void selectEvent(int row);

 signals:
  /// The protocol was stored under `id`.
  void saved(qint64 id);

 private:
  void onEventSelected();
  void onEventEdited();
  void onAddEvent();
  void onDuplicateEvent();
  void onRemoveEvent();
  void onMoveEvent(int delta);
  void validateCurrentEvent();
  int currentRow() const;
  void setGeneralMessage(const QString& message);
  void markModified();

  UiContext& context_;
  int64_t id_ = 0;
  bool modified_ = false;
  bool loading_ = false;
  FieldMessages messages_;
  QLabel* heading_;
  QLabel* general_;
  QLineEdit* name_;
  QPlainTextEdit* description_;
  QLineEdit* source_;
  ProtocolEventModel* events_;
  QTableView* eventView_;
  EventForm* form_;
  QPushButton* remove_;
  QPushButton* duplicate_;
  QPushButton* up_;
  QPushButton* down_;
  QPushButton* save_;
  QPushButton* saveAsNew_;
};

}  // namespace exo::ui
