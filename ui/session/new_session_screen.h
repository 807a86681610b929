#pragma once
// New session screen: patient, protocol, controller, mode (simulation or exoskeleton with its
// CAN settings), length (duration or gait cycles), speed, friction, force thresholds; each
// value validated with a message next to its field.

#include <QWidget>
#include <functional>
#include <memory>
#include <optional>

#include "ui/common/field_message.h"
#include "ui/session/live_session.h"
#include "ui/ui_context.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QPushButton;
class QRadioButton;
class QSpinBox;

namespace exo::ui {

/// Collects the session parameters and starts the session through the launcher. UI thread.
class NewSessionScreen : public QWidget {
  Q_OBJECT
 public:
  /// Receives a started session (the main window hands it to the live screen).
  using StartedSink = std::function<void(std::unique_ptr<LiveSession>, const SessionRequest&)>;

  explicit NewSessionScreen(UiContext& context, QWidget* parent = nullptr);

  void setStartedSink(StartedSink sink) { sink_ = std::move(sink); }
  /// Rereads patients and protocols, keeping the choices.
  void refresh();
  /// Preselects patient `id`.
  void selectPatient(int64_t id);
  /// Preselects protocol `id` (0: none).
  void selectProtocol(int64_t id);
  /// Disables Start while another session runs.
  void setSessionRunning(bool running);
  /// The request as typed, or nullopt with the first problem shown next to its field.
  std::optional<SessionRequest> validate();
  /// Validates and starts the session in the background; the sink receives it when it runs
  /// (the reason is shown above the form when it does not start). False when the fields are
  /// refused or a session runs already.
  bool start();
  /// True while a session is being started.
  bool isStarting() const { return starting_; }
  const FieldMessages& messages() const { return messages_; }

 signals:
  /// The clinician wants to edit the chosen protocol (0: a new one).
  void editProtocolRequested(qint64 protocol_id);

 private:
  void updateModeWidgets();
  void setGeneralMessage(const QString& message);

  UiContext& context_;
  StartedSink sink_;
  FieldMessages messages_;
  bool running_ = false;
  bool starting_ = false;
  QLabel* general_;
  QComboBox* patient_;
  QComboBox* protocol_;
  QComboBox* controller_;
  QRadioButton* simulation_;
  QRadioButton* hardware_;
  QComboBox* canPlugin_;
  QLineEdit* canInterface_;
  QLabel* hardwareNote_;
  QWidget* canBox_;
  QRadioButton* byDuration_;
  QRadioButton* byCycles_;
  QDoubleSpinBox* duration_;
  QSpinBox* cycles_;
  QDoubleSpinBox* speed_;
  QDoubleSpinBox* support_;
  QDoubleSpinBox* friction_;
  QDoubleSpinBox* fMaxHip_;
  QDoubleSpinBox* fMaxKnee_;
  QDoubleSpinBox* fMin_;
  QDoubleSpinBox* threshold_;
  QSpinBox* seed_;
  QPlainTextEdit* notes_;
  QPushButton* start_;
};

}  // namespace exo::ui
