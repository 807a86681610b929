#include "core/gait/reference_gait.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace exo {
namespace {

constexpr int kNearestTableSize = 400;

// Catmull-Rom value and derivative (per unit of the parameter u in [0, 1]) of p1..p2.
inline void CatmullRom(double p0, double p1, double p2, double p3, double u, double* value,
                       double* slope) {
  const double u2 = u * u, u3 = u2 * u;
  *value = 0.5 * (2 * p1 + (-p0 + p2) * u + (2 * p0 - 5 * p1 + 4 * p2 - p3) * u2 +
                  (-p0 + 3 * p1 - 3 * p2 + p3) * u3);
  *slope = 0.5 * ((-p0 + p2) + 2 * (2 * p0 - 5 * p1 + 4 * p2 - p3) * u +
                  3 * (-p0 + 3 * p1 - 3 * p2 + p3) * u2);
}

}  // namespace

double WrapPhase(double phase) {
  double w = phase - std::floor(phase);
  return w >= 1.0 ? 0.0 : w;
}

ReferenceGait::ReferenceGait(std::vector<GaitFrame> frames, double cycle_duration_s)
    : frames_(std::move(frames)), cycle_duration_s_(cycle_duration_s) {
  if (frames_.size() < 4) {
    throw std::invalid_argument("reference gait needs at least 4 key frames, got " +
                                std::to_string(frames_.size()));
  }
  if (!(cycle_duration_s_ > 0)) {
    throw std::invalid_argument("reference gait cycle duration must be > 0 s, got " +
                                std::to_string(cycle_duration_s_));
  }
  stride_ = frames_.back().root_pos.x() - frames_.front().root_pos.x();
  nearest_table_.resize(kNearestTableSize);
  for (int i = 0; i < kNearestTableSize; ++i) {
    NearestGaitPoint& p = nearest_table_[i];
    p.phase = static_cast<double>(i) / kNearestTableSize;
    const GaitState g = At(p.phase);
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      p.q[e] = g.q[kExoJointIndex[e]];
      p.qd[e] = g.qd[kExoJointIndex[e]];
    }
  }
}

void ReferenceGait::JointAngles(double phase, double* q) const {
  const int n = static_cast<int>(frames_.size()) - 1;  // intervals in the loop
  const double s = WrapPhase(phase) * n;
  const int i1 = std::min(static_cast<int>(s), n - 1);
  const double u = s - i1;
  const auto& f0 = frames_[(i1 - 1 + n) % n];
  const auto& f1 = frames_[i1];
  const auto& f2 = frames_[i1 + 1];
  const auto& f3 = frames_[(i1 + 2) % n];
  double slope;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    CatmullRom(f0.q[j], f1.q[j], f2.q[j], f3.q[j], u, &q[j], &slope);
  }
}

GaitState ReferenceGait::At(double phase) const {
  GaitState st;
  const int n = static_cast<int>(frames_.size()) - 1;
  const double s = WrapPhase(phase) * n;
  const int i1 = std::min(static_cast<int>(s), n - 1);
  const double u = s - i1;
  const double frame_dt = cycle_duration_s_ / n;
  // the four neighbours across the loop; RootAt shifts wrapped frames by whole strides
  const GaitFrame& f0 = frames_[(i1 - 1 + n) % n];
  const GaitFrame& f1 = frames_[i1];
  const GaitFrame& f2 = frames_[i1 + 1];
  const GaitFrame& f3 = frames_[(i1 + 2) % n];
  for (std::size_t j = 0; j < kJointCount; ++j) {
    double slope;
    CatmullRom(f0.q[j], f1.q[j], f2.q[j], f3.q[j], u, &st.q[j], &slope);
    st.qd[j] = slope / frame_dt;
  }
  const Eigen::Vector3d p0 = RootAt(i1 - 1), p1 = RootAt(i1), p2 = RootAt(i1 + 1),
                        p3 = RootAt(i1 + 2);
  for (int k = 0; k < 3; ++k) {
    double slope;
    CatmullRom(p0[k], p1[k], p2[k], p3[k], u, &st.root_pos[k], &slope);
    st.root_vel[k] = slope / frame_dt;
  }
  st.root_quat = f1.root_quat.slerp(u, f2.root_quat).normalized();
  // angular velocity of the slerp between the two key frames (constant over the interval)
  const Eigen::AngleAxisd delta(f2.root_quat * f1.root_quat.conjugate());
  st.root_angvel = delta.axis() * (delta.angle() / frame_dt);
  return st;
}

Eigen::Quaterniond ReferenceGait::SmoothRootRotation(double phase) const {
  const int n = static_cast<int>(frames_.size()) - 1;
  const double s = WrapPhase(phase) * n;
  const int i1 = std::min(static_cast<int>(s), n - 1);
  const double u = s - i1;
  const Eigen::Quaterniond& q1 = frames_[i1].root_quat;
  // the neighbours' rotations relative to key frame i1, as rotation vectors (world frame)
  const auto relative = [&q1](const GaitFrame& f) {
    const Eigen::AngleAxisd a(f.root_quat * q1.conjugate());
    return Eigen::Vector3d(a.axis() * a.angle());
  };
  const Eigen::Vector3d v0 = relative(frames_[(i1 - 1 + n) % n]), v2 = relative(frames_[i1 + 1]),
                        v3 = relative(frames_[(i1 + 2) % n]);
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    double slope;
    CatmullRom(v0[k], 0.0, v2[k], v3[k], u, &v[k], &slope);
  }
  const double angle = v.norm();
  if (angle == 0) return q1;
  return (Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle)) * q1).normalized();
}

Eigen::Vector3d ReferenceGait::RootAt(int i) const {
  const int n = static_cast<int>(frames_.size()) - 1;
  const int cycles = i >= 0 ? i / n : -((-i + n - 1) / n);
  Eigen::Vector3d p = frames_[i - cycles * n].root_pos;
  p.x() += cycles * stride_;
  return p;
}

NearestGaitPoint ReferenceGait::NearestPoint(
    const std::array<double, kExoJointCount>& exo_q) const {
  NearestGaitPoint best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kNearestTableSize; ++i) {
    double d2 = 0;
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      const double d = nearest_table_[i].q[e] - exo_q[e];
      d2 += d * d;
    }
    if (d2 < best_d2) {
      best_d2 = d2;
      best = nearest_table_[i];
    }
  }
  best.distance = std::sqrt(best_d2);
  return best;
}

}  // namespace exo
