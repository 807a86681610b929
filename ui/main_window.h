#pragma once
// The clinician's main window: navigation between the screens, the session status and the
// emergency stop that is always visible, the background-task bar.

#include <QMainWindow>

#include "ui/session/live_session.h"
#include "ui/ui_context.h"

class QCloseEvent;
class QLabel;
class QListWidget;
class QPushButton;
class QStackedWidget;

namespace exo::ui {

class LiveSessionScreen;
class NewSessionScreen;
class PatientsScreen;
class ProtocolsScreen;
class SessionReviewScreen;
class SettingsScreen;
class TaskRunner;
class TrialReportScreen;

/// Builds the screens on `context` and connects them. UI thread.
class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  enum class Screen { kPatients, kProtocols, kNewSession, kLive, kReview, kTrialReport, kSettings };

  /// `context` outlives the window; the window sets context.tasks to its task runner.
  explicit MainWindow(UiContext& context, QWidget* parent = nullptr);
  ~MainWindow() override;

  void showScreen(Screen screen);
  Screen currentScreen() const;

  PatientsScreen* patients() const { return patients_; }
  ProtocolsScreen* protocols() const { return protocols_; }
  NewSessionScreen* newSession() const { return newSession_; }
  LiveSessionScreen* live() const { return live_; }
  SessionReviewScreen* review() const { return review_; }
  TrialReportScreen* trialReport() const { return trial_; }
  SettingsScreen* settingsScreen() const { return settings_; }
  TaskRunner* tasks() const { return tasks_; }
  QPushButton* emergencyStopButton() const { return estop_; }

  /// Sends the emergency stop to the running session (the button and Esc call this).
  void emergencyStop();
  /// Starts `request` through the launcher and shows it live (scripts; the New session
  /// screen does the same after validating its fields). Throws what the launcher throws.
  void startSession(const SessionRequest& request);

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void onSessionStarted();
  void onSessionStored();
  void updateSessionStatus();

  UiContext& context_;
  TaskRunner* tasks_;
  QListWidget* nav_;
  QStackedWidget* stack_;
  QLabel* sessionStatus_;
  QPushButton* estop_;
  PatientsScreen* patients_;
  ProtocolsScreen* protocols_;
  NewSessionScreen* newSession_;
  LiveSessionScreen* live_;
  SessionReviewScreen* review_;
  TrialReportScreen* trial_;
  SettingsScreen* settings_;
};

}  // namespace exo::ui
