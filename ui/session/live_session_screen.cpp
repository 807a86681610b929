#include "ui/session/live_session_screen.h"

#include <QCoreApplication>
#include <QDateTime>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSplitter>
#include <QTimer>
#include <QVBoxLayout>
#include <cmath>

#include "ui/common/background_task.h"
#include "ui/session/frame_view.h"
#include "ui/session/live_charts.h"
#include "ui/session/render_thread.h"
#include "ui/session/support_view.h"
#include "ui/settings/ui_settings.h"

namespace exo::ui {
namespace {

constexpr int kTimerMs = 33;             // ~30 Hz pull (DESIGN.md: 25-30 Hz)
constexpr std::size_t kRecent = 1024;    // the runner's ring: > 6 s at 100 Hz
constexpr double kFlagHoldS = 0.5;       // a lamp stays lit this long after its flag
const QSize kFrameSize(640, 480);

QLabel* lamp(const QString& name) {
  auto* l = new QLabel;
  l->setObjectName(name);
  l->setAlignment(Qt::AlignCenter);
  l->setMinimumHeight(28);
  l->setMargin(4);
  return l;
}

}  // namespace

LiveSessionScreen::LiveSessionScreen(UiContext& context, QWidget* parent)
    : QWidget(parent),
      context_(context),
      recent_(kRecent),
      timer_(new QTimer(this)),
      frame_(new FrameView),
      charts_(new LiveCharts),
      support_(new SupportView),
      title_(new QLabel),
      banner_(new QLabel),
      elapsed_(new QLabel),
      cycles_(new QLabel),
      balance_(lamp(QStringLiteral("balanceLamp"))),
      abnormal_(lamp(QStringLiteral("abnormalLamp"))),
      corrected_(lamp(QStringLiteral("correctedLamp"))),
      perturbation_(lamp(QStringLiteral("perturbationLamp"))),
      safety_(lamp(QStringLiteral("safetyLamp"))),
      loopInfo_(new QLabel),
      pause_(new QPushButton(tr("Pause (F8)"))),
      stop_(new QPushButton(tr("Stop session"))),
      review_(new QPushButton(tr("Review this session"))) {
  setObjectName(QStringLiteral("liveSessionScreen"));
  QFont big = title_->font();
  big.setPointSizeF(big.pointSizeF() * 1.25);
  big.setBold(true);
  title_->setFont(big);
  title_->setText(tr("No session is running. Start one on the New session screen."));
  banner_->setObjectName(QStringLiteral("liveBanner"));
  banner_->setWordWrap(true);
  banner_->hide();
  QFont mid = elapsed_->font();
  mid.setPointSizeF(mid.pointSizeF() * 1.4);
  elapsed_->setFont(mid);
  elapsed_->setObjectName(QStringLiteral("elapsedLabel"));
  cycles_->setFont(mid);
  cycles_->setObjectName(QStringLiteral("cyclesLabel"));
  loopInfo_->setObjectName(QStringLiteral("loopInfo"));
  pause_->setObjectName(QStringLiteral("pauseButton"));
  pause_->setMinimumHeight(40);
  stop_->setObjectName(QStringLiteral("stopButton"));
  stop_->setMinimumHeight(40);
  review_->setObjectName(QStringLiteral("reviewButton"));
  review_->hide();
  frame_->setCaption(tr("The live view starts with the session."));

  auto* indicators = new QGridLayout;
  indicators->addWidget(elapsed_, 0, 0);
  indicators->addWidget(cycles_, 0, 1);
  indicators->addWidget(balance_, 1, 0, 1, 2);
  indicators->addWidget(abnormal_, 2, 0);
  indicators->addWidget(corrected_, 2, 1);
  indicators->addWidget(perturbation_, 3, 0);
  indicators->addWidget(safety_, 3, 1);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(pause_);
  buttons->addWidget(stop_);
  auto* side = new QVBoxLayout;
  side->addLayout(indicators);
  side->addWidget(support_, 1);
  side->addLayout(buttons);
  side->addWidget(review_);
  side->addWidget(loopInfo_);
  auto* top = new QHBoxLayout;
  top->addWidget(frame_, 3);
  top->addLayout(side, 2);
  auto* topBox = new QWidget;
  topBox->setLayout(top);
  auto* split = new QSplitter(Qt::Vertical);
  split->addWidget(topBox);
  split->addWidget(charts_);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 2);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(title_);
  layout->addWidget(banner_);
  layout->addWidget(split, 1);

  charts_->setAngleUnit(context_.settings.angleUnit());
  connect(&context_.settings, &UiSettings::angleUnitChanged, charts_, &LiveCharts::setAngleUnit);
  connect(timer_, &QTimer::timeout, this, &LiveSessionScreen::onTick);
  connect(pause_, &QPushButton::clicked, this, &LiveSessionScreen::togglePause);
  connect(stop_, &QPushButton::clicked, this, &LiveSessionScreen::stop);
  connect(review_, &QPushButton::clicked, this, [this] {
    if (stored_id_ > 0) emit reviewRequested(stored_id_);
  });
  timer_->setInterval(kTimerMs);
  timer_->setTimerType(Qt::PreciseTimer);
  if (const mjModel* m = context_.launcher.viewModel()) {
    // set up OpenGL now, in the background, so that a session's first frame comes at once
    render_ = std::make_unique<RenderThread>(m, RenderThread::QposSource{}, kFrameSize, 30);
    connect(render_.get(), &RenderThread::failed, this,
            [this](const QString& message) { frame_->setCaption(message); }, Qt::QueuedConnection);
    shared_render_ = true;
    render_->start();
  }

  pause_->setEnabled(false);
  stop_->setEnabled(false);
  setLamp(balance_, false, Qt::gray);
  balance_->setText(tr("Balance: –"));
  abnormal_->setText(tr("Abnormal command"));
  corrected_->setText(tr("Corrected command"));
  perturbation_->setText(tr("Perturbation"));
  safety_->setText(tr("Safety hold"));
  for (QLabel* l : {abnormal_, corrected_, perturbation_, safety_}) setLamp(l, false, Qt::gray);
}

LiveSessionScreen::~LiveSessionScreen() {
  // the render thread reads the session's pose: stop it first
  render_.reset();
  if (session_ && !loop_ended_) {
    session_->post(SessionCommand::kStop);
    session_->finish();
  }
}

void LiveSessionScreen::setLamp(QLabel* l, bool on, const QColor& colour) {
  const QColor bg = on ? colour : QColor(0xee, 0xee, 0xee);
  const QColor fg = on ? Qt::white : QColor(0x70, 0x70, 0x70);
  l->setStyleSheet(QStringLiteral("background:%1; color:%2; border-radius:4px; font-weight:bold;")
                       .arg(bg.name(), fg.name()));
  l->setProperty("lit", on);
}

void LiveSessionScreen::attach(std::unique_ptr<LiveSession> session, const SessionRequest& request) {
  detachView();
  session_ = std::move(session);
  request_ = request;
  loop_ended_ = false;
  stored_id_ = 0;
  last_counted_time_ = -1;
  above_threshold_s_ = 0;
  last_flags_ = 0;
  abnormal_count_ = corrected_count_ = perturbation_count_ = safety_count_ = 0;
  frame_times_ms_.clear();
  frames_shown_ = 0;
  ui_update_ms_sum_ = 0;
  ui_updates_ = 0;
  charts_->clear();
  charts_->setForceThreshold(request.plan.params.safety_threshold_n);
  banner_->hide();
  review_->hide();
  pause_->setEnabled(true);
  pause_->setText(tr("Pause (F8)"));
  stop_->setEnabled(true);
  const SessionParams& p = request.plan.params;
  QString length = p.duration_s ? tr("%1 s").arg(*p.duration_s, 0, 'f', 1)
                                : tr("%n gait cycle(s)", nullptr, p.gait_cycles.value_or(0));
  title_->setText(tr("Session #%1 — %2, %3, %4%5")
                      .arg(session_->sessionId())
                      .arg(QString::fromStdString(p.controller),
                           p.mode == SessionMode::kHardware ? tr("exoskeleton") : tr("simulation"),
                           length,
                           p.body_weight_support_pct > 0
                               ? tr(", body-weight support %1 %").arg(p.body_weight_support_pct, 0, 'f', 0)
                               : QString()));
  started_.start();
  LiveSession* s = session_.get();
  auto source = [s](double* q) { s->copyQpos(q); };
  if (const mjModel* m = session_->model()) {
    if (!(render_ && shared_render_ && render_->nq() == m->nq)) {
      // no renderer ready for this model: one for this session (the first frame takes longer)
      render_ = std::make_unique<RenderThread>(m, RenderThread::QposSource{}, kFrameSize, 30);
      connect(render_.get(), &RenderThread::failed, this,
              [this](const QString& message) { frame_->setCaption(message); }, Qt::QueuedConnection);
      shared_render_ = false;
      render_->start();
    }
    frames_rendered_base_ = render_->framesRendered();
    render_->setSource(source);
    frame_->setCaption(QString());
  } else {
    frame_->setCaption(tr("No model to draw for this session."));
  }
  timer_->start();
  onTick();
}

void LiveSessionScreen::detachView() {
  if (!render_) return;
  render_->setSource({});  // from here on the session's pose is not read any more
  if (!shared_render_) render_.reset();
}

bool LiveSessionScreen::isRunning() const { return session_ && !loop_ended_; }

void LiveSessionScreen::emergencyStop() {
  if (!session_ || loop_ended_) return;
  session_->post(SessionCommand::kEmergencyStop);
}

void LiveSessionScreen::togglePause() {
  if (!isRunning()) return;
  const bool paused = session_->snapshot().paused;
  session_->post(paused ? SessionCommand::kResume : SessionCommand::kPause);
}

void LiveSessionScreen::stop() {
  if (isRunning()) session_->post(SessionCommand::kStop);
}

std::optional<SessionResult> LiveSessionScreen::endAndWait(SessionCommand command) {
  if (!session_) return std::nullopt;
  if (loop_ended_) {
    // the task runner is storing it: wait for onStored()
    while (session_) QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    return std::nullopt;
  }
  session_->post(command);
  timer_->stop();
  detachView();
  loop_ended_ = true;
  auto session = session_;  // session_ stays set until onStored()
  SessionResult r = session->finish();
  showOutcome(session->snapshot());
  onStored(r);
  return r;
}

std::optional<SessionSnapshot> LiveSessionScreen::currentSnapshot() const {
  if (!session_) return std::nullopt;
  return session_->snapshot();
}

QImage LiveSessionScreen::currentFrame() const { return frame_->frame(); }

LiveSessionScreen::ViewStats LiveSessionScreen::viewStats() const {
  ViewStats s;
  s.frames_shown = frames_shown_;
  if (render_) {
    s.frames_rendered = render_->framesRendered() - frames_rendered_base_;
    s.mean_render_ms = render_->meanRenderMs();
  }
  if (frame_times_ms_.size() >= 2) {
    const double span = static_cast<double>(frame_times_ms_.back() - frame_times_ms_.front()) / 1000.0;
    if (span > 0) s.fps = static_cast<double>(frame_times_ms_.size() - 1) / span;
  }
  s.ui_update_ms = ui_updates_ ? ui_update_ms_sum_ / static_cast<double>(ui_updates_) : 0;
  s.ticks = last_snapshot_.ticks;
  s.realtime_scheduling = session_ && session_->realtimeScheduling();
  s.overruns = last_snapshot_.overruns;
  s.elapsed_s = started_.isValid() ? started_.elapsed() / 1000.0 : 0;
  return s;
}

void LiveSessionScreen::onTick() {
  if (!session_) return;
  QElapsedTimer t;
  t.start();
  const SessionSnapshot snap = session_->snapshot();
  last_snapshot_ = snap;
  const std::size_t n = session_->recentSamples(recent_.data(), recent_.size());
  if (render_) {
    QImage image;
    if (render_->takeFrame(&image)) {
      frame_->setFrame(std::move(image));
      ++frames_shown_;
      const qint64 now = started_.elapsed();
      frame_times_ms_.push_back(now);
      while (!frame_times_ms_.empty() && frame_times_ms_.front() < now - 1000) frame_times_ms_.pop_front();
    }
  }
  if (n > 0) {
    charts_->setSamples(recent_.data(), n);
    // the ZMP trail: the last second
    std::vector<QPointF> trail;
    const double t_end = recent_[n - 1].time_s;
    for (std::size_t i = 0; i < n; ++i) {
      if (recent_[i].time_s >= t_end - 1.0) trail.emplace_back(recent_[i].zmp[0], recent_[i].zmp[1]);
    }
    const Sample& s = recent_[n - 1];
    support_->setState(session_->supportPolygon(), QPointF(s.support_centre[0], s.support_centre[1]),
                       QPointF(s.zmp[0], s.zmp[1]), QPointF(s.cop[0], s.cop[1]), s.zmp_inside(),
                       std::move(trail));
  }
  updateIndicators(snap, n);
  ui_update_ms_sum_ += static_cast<double>(t.nsecsElapsed()) / 1e6;
  ++ui_updates_;
  if (session_->loopEnded() && !loop_ended_) onLoopEnded();
}

QString LiveSessionScreen::balanceText(const Sample& s) {
  if (s.flags & kSampleFallen) return tr("FALL DETECTED");
  // b is one-step capturability (core/control/balance_flag.h), told by the XCoM's margin
  const double margin_cm = s.xcom_margin_m * 100;
  if (s.balanced()) {
    return margin_cm >= 0 ? tr("Balanced: XCoM inside the support polygon (margin %1 cm)").arg(margin_cm, 0, 'f', 1)
                          : tr("Balanced: one step catches the XCoM, %1 cm outside the support polygon")
                                .arg(-margin_cm, 0, 'f', 1);
  }
  // no loaded contact point: there is no polygon to be outside of (the margin is -inf)
  if (s.support_points == 0 || !std::isfinite(s.xcom_margin_m)) {
    return tr("OUT OF BALANCE: no foot carries load");
  }
  return tr("OUT OF BALANCE: XCoM %1 cm outside the support polygon, beyond one step").arg(-margin_cm, 0, 'f', 1);
}

void LiveSessionScreen::updateIndicators(const SessionSnapshot& snap, std::size_t n) {
  const Sample& s = snap.sample;
  const double planned = session_->plannedDuration();
  elapsed_->setText(tr("%1 / %2 s").arg(s.time_s, 0, 'f', 1).arg(planned, 0, 'f', 1));
  const double cycle = session_->gaitCycleDuration();
  const double planned_cycles = cycle > 0 ? planned / cycle : 0;
  cycles_->setText(tr("gait cycles %1 / %2").arg(cycle > 0 ? s.time_s / cycle : 0, 0, 'f', 1)
                       .arg(planned_cycles, 0, 'f', 1));
  // count rising edges of the flags in the samples that are new since the last update
  double latest_abnormal = -1e9, latest_corrected = -1e9, latest_safety = -1e9;
  for (std::size_t i = 0; i < n; ++i) {
    const Sample& r = recent_[i];
    if (r.flags & kSampleAbnormal) latest_abnormal = r.time_s;
    if (r.flags & kSampleCorrected) latest_corrected = r.time_s;
    if (r.flags & kSampleSafetyHold) latest_safety = r.time_s;
    if (r.time_s <= last_counted_time_) continue;
    // a sample stands for the interval since the previous one (as in the session's metrics)
    if ((r.flags & kSampleForceAboveThreshold) && last_counted_time_ >= 0) {
      above_threshold_s_ += r.time_s - last_counted_time_;
    }
    const uint32_t rise = r.flags & ~last_flags_;
    if (rise & kSampleAbnormal) ++abnormal_count_;
    if (rise & kSampleCorrected) ++corrected_count_;
    if (rise & kSamplePerturbed) ++perturbation_count_;
    if (rise & kSampleSafetyHold) ++safety_count_;
    last_flags_ = r.flags;
    last_counted_time_ = r.time_s;
  }
  if (snap.ticks == 0) {
    balance_->setText(tr("Balance: starting…"));
    setLamp(balance_, false, Qt::gray);
  } else {
    balance_->setText(balanceText(s));
    const QColor colour = (s.flags & kSampleFallen) ? QColor(0xb0, 0x00, 0x20)
                          : s.balanced()            ? QColor(0x2e, 0x7d, 0x32)
                                                    : QColor(0xe6, 0x51, 0x00);
    setLamp(balance_, true, colour);
  }
  abnormal_->setText(tr("Abnormal command (%1)").arg(abnormal_count_));
  setLamp(abnormal_, s.time_s - latest_abnormal <= kFlagHoldS, QColor(0xe6, 0x51, 0x00));
  corrected_->setText(tr("Corrected command (%1)").arg(corrected_count_));
  setLamp(corrected_, s.time_s - latest_corrected <= kFlagHoldS, QColor(0x15, 0x65, 0xc0));
  perturbation_->setText(tr("Perturbation (%1): |F| %2 N, %3 s above %4 N")
                             .arg(perturbation_count_)
                             .arg(s.force_n, 0, 'f', 0)
                             .arg(above_threshold_s_, 0, 'f', 1)
                             .arg(request_.plan.params.safety_threshold_n, 0, 'f', 0));
  setLamp(perturbation_, (s.flags & kSamplePerturbed) != 0, QColor(0x6a, 0x1b, 0x9a));
  safety_->setText(tr("Safety hold (%1)").arg(safety_count_));
  setLamp(safety_, s.time_s - latest_safety <= kFlagHoldS, QColor(0xb0, 0x00, 0x20));
  pause_->setText(snap.paused ? tr("Resume (F8)") : tr("Pause (F8)"));
  const ViewStats v = viewStats();
  loopInfo_->setText(tr("control loop: %1 ticks, %2 overruns%3 · live view %4 frames/s")
                         .arg(snap.ticks)
                         .arg(snap.overruns)
                         .arg(v.realtime_scheduling ? tr(" (realtime priority)") : QString())
                         .arg(v.fps, 0, 'f', 1));
}

void LiveSessionScreen::showOutcome(const SessionSnapshot& snap) {
  const double t = snap.sample.time_s;
  QString text;
  QString colour = QStringLiteral("#b00020");
  switch (snap.outcome) {
    case SessionOutcome::kCompleted:
      text = tr("The session completed after %1 s.").arg(t, 0, 'f', 1);
      colour = QStringLiteral("#1b5e20");
      break;
    case SessionOutcome::kStopped:
      text = tr("The session was stopped by the operator at %1 s.").arg(t, 0, 'f', 1);
      colour = QStringLiteral("#37474f");
      break;
    case SessionOutcome::kEmergencyStopped:
      text = tr("EMERGENCY STOP at %1 s: the exoskeleton holds its position. Make the patient "
                "safe before anything else.")
                 .arg(t, 0, 'f', 1);
      break;
    case SessionOutcome::kFallen:
      text = tr("The wearer FELL at %1 s. The session was ended and the exoskeleton holds its "
                "position. The recording up to the fall is kept.")
                 .arg(t, 0, 'f', 1);
      break;
    case SessionOutcome::kFault:
      text = tr("The session ended on a fault at %1 s (see the events in Session review). The "
                "exoskeleton holds its position.")
                 .arg(t, 0, 'f', 1);
      break;
    case SessionOutcome::kRunning:
      text = tr("The session ended.");
      break;
  }
  banner_->setStyleSheet(QStringLiteral("background:%1; color:white; padding:8px; font-weight:bold;").arg(colour));
  banner_->setText(text + QLatin1Char(' ') + tr("Saving the recording…"));
  banner_->show();
}

void LiveSessionScreen::onLoopEnded() {
  loop_ended_ = true;
  // the view keeps drawing the final pose (e.g. after a fall) until the session is stored
  const SessionSnapshot snap = session_->snapshot();
  last_snapshot_ = snap;
  const ViewStats stats = viewStats();
  pause_->setEnabled(false);
  stop_->setEnabled(false);
  showOutcome(snap);
  loopInfo_->setText(tr("control loop: %1 ticks, %2 overruns · live view %3 frames/s")
                         .arg(snap.ticks)
                         .arg(snap.overruns)
                         .arg(stats.fps, 0, 'f', 1));
  emit loopEnded(session_->sessionId());
  auto session = session_;
  auto result = std::make_shared<SessionResult>();
  auto work = [session, result](TaskControl& control) {
    control.setProgress(-1);
    *result = session->finish();
  };
  auto done = [this, result](const TaskOutcome&) { onStored(*result); };
  runTask(context_.tasks, tr("Saving the session"), work, done, /*cancellable=*/false);
}

void LiveSessionScreen::onStored(const SessionResult& result) {
  timer_->stop();
  if (render_) {
    QImage last;
    if (render_->takeFrame(&last)) frame_->setFrame(std::move(last));
  }
  detachView();
  session_.reset();
  stored_id_ = result.session_id;
  QString text = banner_->text();
  text.remove(tr("Saving the recording…"));
  if (result.error.empty()) {
    text += tr("Saved as session #%1 (%2 samples).").arg(result.session_id).arg(result.samples_written);
  } else {
    text += tr("Session #%1: %2").arg(result.session_id).arg(QString::fromStdString(result.error));
  }
  banner_->setText(text);
  review_->setVisible(result.session_id > 0);
  emit sessionStored(result);
}

}  // namespace exo::ui
