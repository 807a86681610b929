#pragma once
// Settings screen: database file, CAN plugin and interface, degrees or radians.

#include <QWidget>

#include "ui/ui_context.h"

class QComboBox;
class QLabel;
class QLineEdit;
class QRadioButton;

namespace exo::ui {

/// Edits UiSettings; the angle unit applies at once, the database file at the next start.
/// UI thread.
class SettingsScreen : public QWidget {
  Q_OBJECT
 public:
  explicit SettingsScreen(UiContext& context, QWidget* parent = nullptr);

 private:
  void onBrowse();
  void onApply();

  UiContext& context_;
  QLineEdit* database_;
  QLabel* current_;
  QComboBox* plugin_;
  QLineEdit* interface_;
  QRadioButton* degrees_;
  QRadioButton* radians_;
  QLabel* status_;
};

}  // namespace exo::ui
