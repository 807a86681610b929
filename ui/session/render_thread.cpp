#include "ui/session/render_thread.h"

#include <QMutexLocker>
#include <chrono>
#include <thread>
#include <vector>

#include "core/render/offscreen_renderer.h"

namespace exo::ui {

RenderThread::RenderThread(const mjModel* model, QposSource copy_qpos, QSize size, double rate_hz,
                           QObject* parent)
    : QThread(parent),
      model_(model),
      nq_(model->nq),
      copy_qpos_(std::move(copy_qpos)),
      size_(size),
      rate_hz_(rate_hz > 0 ? rate_hz : 30) {}

RenderThread::~RenderThread() {
  requestStop();
  wait();
}

void RenderThread::setSource(QposSource copy_qpos) {
  QMutexLocker lock(&source_mutex_);
  copy_qpos_ = std::move(copy_qpos);
}

bool RenderThread::takeFrame(QImage* out) {
  QMutexLocker lock(&mutex_);
  if (!fresh_) return false;
  *out = std::move(latest_);
  latest_ = QImage();
  fresh_ = false;
  return true;
}

double RenderThread::meanRenderMs() const {
  const uint64_t n = frames_.load(std::memory_order_relaxed);
  return n ? render_us_.load(std::memory_order_relaxed) / 1000.0 / static_cast<double>(n) : 0;
}

QString RenderThread::error() const {
  QMutexLocker lock(&mutex_);
  return error_;
}

void RenderThread::run() {
  using Clock = std::chrono::steady_clock;
  try {
    RenderOptions options;
    options.shadows = false;
    options.reflections = false;
    options.multisamples = 0;
    options.skybox = false;  // a full-screen textured draw: fill cost for nothing clinical
    options.track_body = "pelvis";
    options.distance_m = 3.2;
    options.elevation_deg = -12;
    // the renderer lives on this thread's stack: its OSMesa context is current here only
    OffscreenRenderer renderer(model_, size_.width(), size_.height(), options);
    std::vector<double> qpos(static_cast<std::size_t>(model_->nq));
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz_));
    auto next = Clock::now();
    while (!stop_.load(std::memory_order_acquire)) {
      const auto t0 = Clock::now();
      {
        QMutexLocker lock(&source_mutex_);
        if (!copy_qpos_) {
          lock.unlock();
          std::this_thread::sleep_for(period);
          next = Clock::now();
          continue;
        }
        copy_qpos_(qpos.data());
      }
      const std::vector<uint8_t>& rgb = renderer.RenderFromQpos(qpos.data());
      QImage image(rgb.data(), size_.width(), size_.height(), size_.width() * 3, QImage::Format_RGB888);
      QImage copy = image.copy();  // the renderer reuses its buffer for the next frame
      render_us_.fetch_add(static_cast<uint64_t>(
                               std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - t0).count()),
                           std::memory_order_relaxed);
      {
        QMutexLocker lock(&mutex_);
        latest_ = std::move(copy);
        fresh_ = true;
      }
      frames_.fetch_add(1, std::memory_order_relaxed);
      next += period;
      const auto now = Clock::now();
      if (now > next) {
        next = now;  // behind: render the next frame at once, never a burst
      } else {
        std::this_thread::sleep_until(next);
      }
    }
  } catch (const std::exception& e) {
    const QString message = tr("The live view cannot draw the model: %1. The session itself is "
                               "not affected; the charts and indicators still show it.")
                                .arg(QString::fromUtf8(e.what()));
    {
      QMutexLocker lock(&mutex_);
      error_ = message;
    }
    emit failed(message);
  }
}

}  // namespace exo::ui
