#pragma once
// Live session screen: the model rendered offscreen, live charts, the ZMP seen from above, the
// balance and command indicators, elapsed time and gait cycles, Pause and Stop. The emergency
// stop button lives in the main window (always visible) and calls emergencyStop().

#include <QElapsedTimer>
#include <QWidget>
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "ui/session/live_session.h"
#include "ui/ui_context.h"

class QLabel;
class QPushButton;
class QTimer;

namespace exo::ui {

class FrameView;
class LiveCharts;
class RenderThread;
class SupportView;

/// Shows one running session. It pulls the snapshot, the recent samples and the latest frame
/// on a 30 Hz timer (DESIGN.md "Threading": never one signal per tick) and sends commands
/// straight to the control loop's queue. UI thread.
class LiveSessionScreen : public QWidget {
  Q_OBJECT
 public:
  /// Live-view figures (issue "Figures").
  struct ViewStats {
    double fps = 0;            ///< new frames shown per second over the last second
    uint64_t frames_shown = 0; ///< since the session started
    uint64_t frames_rendered = 0;
    double mean_render_ms = 0;
    double ui_update_ms = 0;   ///< mean time of one timer update (charts, indicators)
    uint64_t ticks = 0, overruns = 0;
    double elapsed_s = 0;      ///< wall time since the session started
    bool realtime_scheduling = false;  ///< the control thread runs with SCHED_FIFO
  };

  explicit LiveSessionScreen(UiContext& context, QWidget* parent = nullptr);
  ~LiveSessionScreen() override;

  /// Takes over a started session: starts the live view and the pull timer.
  void attach(std::unique_ptr<LiveSession> session, const SessionRequest& request);
  /// True from attach() until the session's control loop has ended.
  bool isRunning() const;
  /// True while a session is attached (running or being saved).
  bool hasSession() const { return session_ != nullptr; }
  /// Sends the emergency stop to the control loop at once (applied at its next tick).
  void emergencyStop();
  /// Pause / resume.
  void togglePause();
  /// Ends the session normally (operator stop).
  void stop();
  /// Stops the session if it runs and waits until it is stored (closing the window). Returns
  /// the result, or nullopt if no session was attached.
  std::optional<SessionResult> endAndWait(SessionCommand command = SessionCommand::kStop);
  ViewStats viewStats() const;
  /// The control loop's snapshot now (not the one of the last timer update); nullopt when no
  /// session is attached.
  std::optional<SessionSnapshot> currentSnapshot() const;
  /// The frame shown last (tests, screenshots).
  QImage currentFrame() const;
  /// What the balance lamp says about sample `s`: fall, balanced with the ZMP's margin, out of
  /// balance by how far, or no loaded foot (no support polygon). Any thread.
  static QString balanceText(const Sample& s);

 signals:
  /// The control loop ended and the session is being stored.
  void loopEnded(qint64 session_id);
  /// The session is stored (or what failed is in `result.error`).
  void sessionStored(const exo::ui::SessionResult& result);
  /// The clinician wants to review the stored session.
  void reviewRequested(qint64 session_id);

 private:
  void onTick();
  void onLoopEnded();
  void onStored(const SessionResult& result);
  void detachView();
  void showOutcome(const SessionSnapshot& snap);
  void updateIndicators(const SessionSnapshot& snap, std::size_t n);
  void setLamp(QLabel* lamp, bool on, const QColor& colour);

  UiContext& context_;
  std::shared_ptr<LiveSession> session_;
  SessionRequest request_;
  std::unique_ptr<RenderThread> render_;
  bool shared_render_ = false;       // render_ outlives sessions (launcher's view model)
  uint64_t frames_rendered_base_ = 0;  // render_->framesRendered() when the session began
  std::vector<Sample> recent_;
  QTimer* timer_;
  bool loop_ended_ = false;
  int64_t stored_id_ = 0;

  // view statistics
  QElapsedTimer started_;
  std::deque<qint64> frame_times_ms_;
  uint64_t frames_shown_ = 0;
  double ui_update_ms_sum_ = 0;
  uint64_t ui_updates_ = 0;
  SessionSnapshot last_snapshot_;

  // events counted as the samples arrive (rising edges)
  double last_counted_time_ = -1;
  double above_threshold_s_ = 0;  ///< time with |F| above the session's threshold, s
  uint32_t last_flags_ = 0;
  int abnormal_count_ = 0, corrected_count_ = 0, perturbation_count_ = 0, safety_count_ = 0;

  FrameView* frame_;
  LiveCharts* charts_;
  SupportView* support_;
  QLabel* title_;
  QLabel* banner_;
  QLabel* elapsed_;
  QLabel* cycles_;
  QLabel* balance_;
  QLabel* abnormal_;
  QLabel* corrected_;
  QLabel* perturbation_;
  QLabel* safety_;
  QLabel* loopInfo_;
  QPushButton* pause_;
  QPushButton* stop_;
  QPushButton* review_;
};

}  // namespace exo::ui
