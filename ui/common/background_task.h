#pragma once
// Long work off the UI thread with a progress bar and a cancel button (issue: evaluation,
// report generation, export, batches of trials). The job reports progress into atomics that the
// UI polls with a timer (DESIGN.md "Threading": never one signal per step).

#include <QMutex>
#include <QPointer>
#include <QString>
#include <QWidget>
#include <atomic>
#include <functional>
#include <memory>
#include <vector>

class QLabel;
class QProgressBar;
class QPushButton;
class QThread;
class QTimer;

namespace exo::ui {

/// The job's side: progress, status text and the cancel request. Any thread.
class TaskControl {
 public:
  /// Fraction done in [0, 1]; a negative value shows a busy indicator.
  void setProgress(double fraction);
  /// One line saying what the job does now.
  void setText(const QString& text);
  /// True once the clinician pressed Cancel (the job stops at its next check and keeps what it
  /// finished).
  bool cancelled() const { return cancelled_.load(std::memory_order_acquire); }
  void cancel() { cancelled_.store(true, std::memory_order_release); }
  /// Fraction done (negative: unknown).
  double progress() const { return permille_.load(std::memory_order_relaxed) / 1000.0; }
  QString text() const;

 private:
  std::atomic<int> permille_{-1000};
  std::atomic<bool> cancelled_{false};
  mutable QMutex mutex_;
  QString text_;
};

/// How a job ended, handed to its completion callback on the UI thread.
struct TaskOutcome {
  bool ok = true;         ///< false: the job threw; `error` says what happened and what to do
  bool cancelled = false; ///< the clinician cancelled (the job may still have finished)
  QString error;
};

/// Runs jobs on their own threads and shows the latest one's progress with a Cancel button.
/// Lives in the main window's status bar; screens get a pointer to it. UI thread only.
class TaskRunner : public QWidget {
  Q_OBJECT
 public:
  using Work = std::function<void(TaskControl&)>;
  using Done = std::function<void(const TaskOutcome&)>;

  explicit TaskRunner(QWidget* parent = nullptr);
  /// Waits for every job after asking it to cancel (a job must check cancelled()).
  ~TaskRunner() override;

  /// Starts `work` on a new thread; `done` runs on the UI thread when it returns or throws.
  /// `title` is a translated phrase ("Exporting the report") used in the bar and in errors.
  /// `cancellable` shows the Cancel button.
  void run(const QString& title, Work work, Done done, bool cancellable = true);
  /// Jobs still running.
  int activeCount() const { return static_cast<int>(jobs_.size()); }
  /// Asks every job to stop.
  void cancelAll();

 signals:
  /// A job ended (after its `done` callback ran).
  void jobFinished();

 private:
  struct Job {
    QString title;
    std::shared_ptr<TaskControl> control;
    std::shared_ptr<TaskOutcome> outcome;
    QThread* thread = nullptr;
    Done done;
    bool cancellable = true;
  };
  void onPoll();
  void onCancelClicked();
  void finishJob(QThread* thread);

  std::vector<Job> jobs_;
  QLabel* label_;
  QProgressBar* bar_;
  QPushButton* cancel_;
  QTimer* poll_;
};

/// Runs `work` on `tasks`, or, without a runner (a screen built on its own, as in tests), here
/// on the UI thread; `done` sees the outcome either way (a throw becomes !ok with the message
/// for `title`). UI thread.
void runTask(TaskRunner* tasks, const QString& title, TaskRunner::Work work, TaskRunner::Done done,
             bool cancellable = true);

}  // namespace exo::ui
