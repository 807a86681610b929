#include "core/control/observation.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace exo {

void BuildObservation(const RobotState& s, const GaitState& ref, double phase, float* out) {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    out[i] = static_cast<float>(ref.q[i]);
    out[30 + i] = static_cast<float>(s.q[i]);
    out[60 + i] = static_cast<float>(0.1 * s.qd[i]);
  }
  const Eigen::Matrix3d& rot = s.pelvis_rot;
  const double yaw = std::atan2(rot(1, 0), rot(0, 0));
  const Eigen::Matrix2d heading = Eigen::Rotation2Dd(-yaw).toRotationMatrix();
  const Eigen::Vector3d& pelvis = s.pelvis_pos;
  const Eigen::Vector3d& vel = s.pelvis_vel;
  const Eigen::Vector2d vel_h = heading * vel.head<2>();
  const Eigen::Vector3d& gyro = s.pelvis_gyro;
  const Eigen::Vector3d up = rot.transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector2d zmp = heading * (s.zmp - pelvis.head<2>());
  const Eigen::Vector2d centre =
      s.support.size() > 0 ? Eigen::Vector2d(heading * (s.support_centre - pelvis.head<2>()))
                           : Eigen::Vector2d::Zero();
  float* o = out + 90;
  *o++ = static_cast<float>(pelvis.z());
  *o++ = static_cast<float>(vel_h.x());
  *o++ = static_cast<float>(vel_h.y());
  *o++ = static_cast<float>(vel.z());
  for (int k = 0; k < 3; ++k) *o++ = static_cast<float>(gyro[k]);
  for (int k = 0; k < 3; ++k) *o++ = static_cast<float>(up[k]);
  // a ZMP far away (near free fall) carries no more information than "far": clip to ±1 m
  *o++ = static_cast<float>(std::clamp(zmp.x(), -1.0, 1.0));
  *o++ = static_cast<float>(std::clamp(zmp.y(), -1.0, 1.0));
  *o++ = static_cast<float>(centre.x());
  *o++ = static_cast<float>(centre.y());
  *o++ = s.zmp_inside ? 1.0f : 0.0f;
  *o++ = static_cast<float>(s.force_n / 100.0);
  for (int k = 0; k < 4; ++k) *o++ = static_cast<int>(s.force_leg) == k ? 1.0f : 0.0f;
  const double angle = 2 * M_PI * phase;
  *o++ = static_cast<float>(std::sin(angle));
  *o++ = static_cast<float>(std::cos(angle));
  *o++ = static_cast<float>(std::sin(yaw));
  *o++ = static_cast<float>(std::cos(yaw));
  *o++ = static_cast<float>(s.force_local.x() / 100.0);
  *o++ = static_cast<float>(s.force_local.z() / 100.0);
}

void ActionToTargets(const GaitState& ref, const float* action, JointTargets* targets) {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const auto unit = [](float a) { return std::isfinite(a) ? std::clamp<double>(a, -1.0, 1.0) : 0.0; };
    targets->q[i] = ref.q[i] + kActionPositionScale * unit(action[i]);
    targets->qd[i] = ref.qd[i] + kActionVelocityScale * unit(action[kJointCount + i]);
  }
}

void ReferenceTargets(const GaitState& reference, JointTargets* targets) {
  targets->q = reference.q;
  targets->qd = reference.qd;
}

void ExoReferenceTargets(const GaitState& reference, JointTargets* targets) {
  for (std::size_t j : kExoJointIndex) {
    targets->q[j] = reference.q[j];
    targets->qd[j] = reference.qd[j];
  }
}

}  // namespace exo
