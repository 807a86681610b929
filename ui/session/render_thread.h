#pragma once
// The live view's renderer on its own thread (DESIGN.md "Threading": an OSMesa context is
// current in one thread only; the renderer copies qpos under a short lock).

#include <mujoco/mujoco.h>

#include <QImage>
#include <QMutex>
#include <QString>
#include <QThread>
#include <atomic>
#include <cstdint>
#include <functional>

namespace exo::ui {

/// Owns an OffscreenRenderer, created and used only inside run(). About `rate_hz` times a
/// second it copies the pose through the current source, renders it (camera following the
/// pelvis, shadows, reflections, skybox and multisampling off: DESIGN.md, software GL) and keeps
/// the image as the latest frame. The UI takes the latest frame on its own timer (takeFrame),
/// so a slow UI skips frames instead of queueing them. Without a source it idles: the live
/// screen starts it once with the launcher's model, so the first frame of a session needs no
/// OpenGL set-up, and points it at each session in turn.
class RenderThread : public QThread {
  Q_OBJECT
 public:
  using QposSource = std::function<void(double*)>;

  /// `model` must stay valid until the renderer has copied it (the first moments of run()) —
  /// in practice until the thread has finished. `copy_qpos` (may be empty: idle) must stay valid
  /// until it is replaced by setSource() or the thread has finished. `size` is the image size.
  RenderThread(const mjModel* model, QposSource copy_qpos, QSize size, double rate_hz = 30,
               QObject* parent = nullptr);
  /// Replaces the pose source (empty: idle). When it returns, the old source is no longer
  /// called. Any thread.
  void setSource(QposSource copy_qpos);
  /// Generalized positions the model has (what a source must fill).
  int nq() const { return nq_; }
  /// Stops and waits.
  ~RenderThread() override;

  /// Asks the loop to end after the frame in progress. Any thread.
  void requestStop() { stop_.store(true, std::memory_order_release); }
  /// Moves the latest frame into `out` if one arrived since the last call. Any thread.
  bool takeFrame(QImage* out);
  /// Frames rendered so far. Any thread.
  uint64_t framesRendered() const { return frames_.load(std::memory_order_relaxed); }
  /// Mean time to render one frame, ms (0 before the first). Any thread.
  double meanRenderMs() const;
  /// Why rendering stopped ("" while fine). Any thread.
  QString error() const;

 signals:
  /// Rendering failed for good (emitted from the render thread; connect queued).
  void failed(const QString& message);

 protected:
  void run() override;

 private:
  const mjModel* model_;
  const int nq_;
  QMutex source_mutex_;  // guards copy_qpos_ and its calls
  QposSource copy_qpos_;
  QSize size_;
  double rate_hz_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> frames_{0};
  std::atomic<uint64_t> render_us_{0};
  mutable QMutex mutex_;  // guards latest_, fresh_, error_
  QImage latest_;
  bool fresh_ = false;
  QString error_;
};

}  // namespace exo::ui
