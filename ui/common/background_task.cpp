#include "ui/common/background_task.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QMutexLocker>
#include <QProgressBar>
#include <QPushButton>
#include <QThread>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <exception>

#include "ui/common/user_message.h"

namespace exo::ui {

void TaskControl::setProgress(double fraction) {
  const int p = fraction < 0 ? -1000 : static_cast<int>(std::lround(std::min(fraction, 1.0) * 1000));
  permille_.store(p, std::memory_order_relaxed);
}

void TaskControl::setText(const QString& text) {
  QMutexLocker lock(&mutex_);
  text_ = text;
}

QString TaskControl::text() const {
  QMutexLocker lock(&mutex_);
  return text_;
}

TaskRunner::TaskRunner(QWidget* parent)
    : QWidget(parent),
      label_(new QLabel(this)),
      bar_(new QProgressBar(this)),
      cancel_(new QPushButton(tr("Cancel"), this)),
      poll_(new QTimer(this)) {
  setObjectName(QStringLiteral("taskRunner"));
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(label_);
  bar_->setMinimumWidth(180);
  bar_->setRange(0, 1000);
  layout->addWidget(bar_);
  cancel_->setObjectName(QStringLiteral("cancelTask"));
  layout->addWidget(cancel_);
  connect(cancel_, &QPushButton::clicked, this, &TaskRunner::onCancelClicked);
  connect(poll_, &QTimer::timeout, this, &TaskRunner::onPoll);
  poll_->setInterval(100);
  hide();
}

TaskRunner::~TaskRunner() {
  cancelAll();
  for (Job& j : jobs_) {
    j.thread->wait();
    delete j.thread;
  }
}

void TaskRunner::run(const QString& title, Work work, Done done, bool cancellable) {
  Job job;
  job.title = title;
  job.control = std::make_shared<TaskControl>();
  job.outcome = std::make_shared<TaskOutcome>();
  job.done = std::move(done);
  job.cancellable = cancellable;
  job.control->setText(title);
  auto control = job.control;
  auto outcome = job.outcome;
  job.thread = QThread::create([work = std::move(work), control, outcome, title] {
    try {
      work(*control);
    } catch (const std::exception& e) {
      outcome->ok = false;
      outcome->error = clinicianMessage(title, e);
    } catch (...) {
      outcome->ok = false;
      outcome->error = tr("%1 failed for an unknown reason.").arg(title);
    }
    outcome->cancelled = control->cancelled();
  });
  QThread* thread = job.thread;
  // QThread::finished is emitted from the job's thread; the queued connection runs us here
  connect(thread, &QThread::finished, this, [this, thread] { finishJob(thread); },
          Qt::QueuedConnection);
  jobs_.push_back(std::move(job));
  thread->start();
  show();
  onPoll();
  poll_->start();
}

void TaskRunner::cancelAll() {
  for (Job& j : jobs_) j.control->cancel();
}

void TaskRunner::onCancelClicked() {
  if (!jobs_.empty()) {
    jobs_.back().control->cancel();
    cancel_->setEnabled(false);
    label_->setText(tr("Cancelling: %1…").arg(jobs_.back().title));
  }
}

void TaskRunner::onPoll() {
  if (jobs_.empty()) {
    poll_->stop();
    hide();
    return;
  }
  const Job& j = jobs_.back();
  const double p = j.control->progress();
  if (p < 0) {
    bar_->setRange(0, 0);  // busy indicator
  } else {
    bar_->setRange(0, 1000);
    bar_->setValue(static_cast<int>(p * 1000));
  }
  if (!j.control->cancelled()) {
    QString text = j.control->text();
    if (jobs_.size() > 1) text += tr(" (+%n more)", nullptr, static_cast<int>(jobs_.size() - 1));
    label_->setText(text);
  }
  cancel_->setVisible(j.cancellable);
  cancel_->setEnabled(!j.control->cancelled());
}

void TaskRunner::finishJob(QThread* thread) {
  auto it = std::find_if(jobs_.begin(), jobs_.end(), [thread](const Job& j) { return j.thread == thread; });
  if (it == jobs_.end()) return;
  Job job = std::move(*it);
  jobs_.erase(it);
  job.thread->wait();
  job.thread->deleteLater();
  onPoll();
  if (job.done) job.done(*job.outcome);
  emit jobFinished();
}

void runTask(TaskRunner* tasks, const QString& title, TaskRunner::Work work, TaskRunner::Done done,
             bool cancellable) {
  if (tasks) {
    tasks->run(title, std::move(work), std::move(done), cancellable);
    return;
  }
  TaskOutcome outcome;
  TaskControl control;
  try {
    work(control);
  } catch (const std::exception& e) {
    outcome.ok = false;
    outcome.error = clinicianMessage(title, e);
  }
  done(outcome);
}

}  // namespace exo::ui
