#pragma once
// Protocols screen: the stored perturbation protocols and their editor.

#include <QWidget>

#include "ui/ui_context.h"

class QListWidget;
class QPushButton;

namespace exo::ui {

class ProtocolEditor;

/// Lists protocols (name, number of events) and edits the selected one. UI thread.
class ProtocolsScreen : public QWidget {
  Q_OBJECT
 public:
  explicit ProtocolsScreen(UiContext& context, QWidget* parent = nullptr);

  /// Rereads the list, keeping the selection.
  void refresh();
  /// Shows protocol `id` in the editor.
  void selectProtocol(int64_t id);
  ProtocolEditor* editor() const { return editor_; }

 signals:
  /// A protocol was stored or deleted.
  void protocolsChanged();

 private:
  void onCurrentChanged();
  void onNew();
  void onDelete();
  void onImport();
  void onExport();

  UiContext& context_;
  QListWidget* list_;
  ProtocolEditor* editor_;
  QPushButton* delete_;
  bool loading_ = false;
};

}  // namespace exo::ui
