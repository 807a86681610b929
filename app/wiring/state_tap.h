#pragma once
// A Backend decorator on the control thread: keeps copies of what the live view needs that the
// runner's snapshot does not carry (the support polygon; on hardware, a model pose built from
// the measured state), and asks for realtime scheduling of the control thread.

#include <pthread.h>
#include <sched.h>

#include <Eigen/Geometry>
#include <atomic>
#include <mutex>
#include <vector>

#include "core/control/backend.h"
#include "core/gait/joints.h"
#include "core/geometry/convex_polygon.h"

namespace exo::app {

/// Passes every call to `inner`. Read() copies the support polygon (fixed size) and, when
/// `pose_nq` is 7 + 30 (free root + the 30 joints in model order), the pose as qpos, under a
/// short lock: no allocation on the control thread. With `realtime`, the first Read() asks for
/// SCHED_FIFO (without the privilege the loop stays at normal priority).
class StateTap final : public Backend {
 public:
  StateTap(Backend& inner, bool realtime, int pose_nq = 0)
      : inner_(inner), want_realtime_(realtime),
        qpos_(pose_nq == 7 + static_cast<int>(kJointCount) ? pose_nq : 0) {}

  /// Any thread.
  bool RealtimeScheduling() const { return realtime_.load(std::memory_order_relaxed); }
  /// Any thread: the support polygon of the latest tick.
  ConvexPolygon Polygon() const {
    std::lock_guard lock(mutex_);
    return polygon_;
  }
  /// True when Read() builds a pose (hardware: the model is drawn from the measured state).
  bool HasPose() const { return !qpos_.empty(); }
  /// Any thread: the pose of the latest tick (HasPose() only; nq values).
  void CopyPose(double* out) const {
    std::lock_guard lock(mutex_);
    std::copy(qpos_.begin(), qpos_.end(), out);
  }

  std::string_view Name() const override { return inner_.Name(); }
  double ControlPeriod() const override { return inner_.ControlPeriod(); }
  bool SimulatesTime() const override { return inner_.SimulatesTime(); }
  BackendStatus Read(RobotState* state) noexcept override {
    if (want_realtime_) {
      want_realtime_ = false;
      sched_param param{};
      param.sched_priority = kControlPriority;
      realtime_.store(pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0,
                      std::memory_order_relaxed);
    }
    const BackendStatus s = inner_.Read(state);
    std::lock_guard lock(mutex_);
    polygon_ = state->support;
    if (!qpos_.empty()) {
      const Eigen::Quaterniond q(state->pelvis_rot);
      qpos_[0] = state->pelvis_pos.x();
      qpos_[1] = state->pelvis_pos.y();
      qpos_[2] = state->pelvis_pos.z();
      qpos_[3] = q.w();
      qpos_[4] = q.x();
      qpos_[5] = q.y();
      qpos_[6] = q.z();
      for (std::size_t i = 0; i < kJointCount; ++i) qpos_[7 + i] = state->q[i];
    }
    return s;
  }
  BackendStatus Apply(const JointTargets& targets) noexcept override { return inner_.Apply(targets); }
  void Hold() noexcept override { inner_.Hold(); }
  BackendHealth Health() const noexcept override { return inner_.Health(); }
  std::size_t TakeEvents(SessionEvent* out, std::size_t max) noexcept override {
    return inner_.TakeEvents(out, max);
  }

 private:
  // below the kernel's own realtime threads (50), above everything at normal priority
  static constexpr int kControlPriority = 20;
  Backend& inner_;
  bool want_realtime_;  // control thread only
  std::atomic<bool> realtime_{false};
  mutable std::mutex mutex_;
  ConvexPolygon polygon_;
  std::vector<double> qpos_;
};

}  // namespace exo::app
