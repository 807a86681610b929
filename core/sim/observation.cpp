#include "core/sim/observation.h"

#include <algorithm>
#include <cmath>

namespace exo {

void BuildObservation(const ExoSimulation& sim, float* out) {
  const GaitState& ref = sim.Reference();
  for (std::size_t i = 0; i < kJointCount; ++i) {
    out[i] = static_cast<float>(ref.q[i]);
    out[30 + i] = static_cast<float>(sim.JointAngle(i));
    out[60 + i] = static_cast<float>(0.1 * sim.JointVelocity(i));
  }
  const Eigen::Matrix3d rot = sim.PelvisRotation();
  const double yaw = std::atan2(rot(1, 0), rot(0, 0));
  const Eigen::Matrix2d heading = Eigen::Rotation2Dd(-yaw).toRotationMatrix();
  const Eigen::Vector3d pelvis = sim.PelvisPosition();
  const Eigen::Vector3d vel = sim.PelvisVelocity();
  const Eigen::Vector2d vel_h = heading * vel.head<2>();
  const Eigen::Vector3d gyro = sim.PelvisAngularVelocity();
  const Eigen::Vector3d up = rot.transpose() * Eigen::Vector3d::UnitZ();
  const BalanceState& b = sim.Balance();
  const Eigen::Vector2d zmp = heading * (b.zmp - pelvis.head<2>());
  const Eigen::Vector2d centre =
      b.support.size() > 0 ? Eigen::Vector2d(heading * (b.support_centre - pelvis.head<2>()))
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
  *o++ = b.inside ? 1.0f : 0.0f;
  const InteractionForceModel& f = sim.Interaction();
  *o++ = static_cast<float>(f.Magnitude() / 100.0);
  for (int k = 0; k < 4; ++k) *o++ = static_cast<int>(f.Leg()) == k ? 1.0f : 0.0f;
  const double angle = 2 * M_PI * sim.Phase();
  *o++ = static_cast<float>(std::sin(angle));
  *o++ = static_cast<float>(std::cos(angle));
}

void ActionToTargets(const ExoSimulation& sim, const float* action, JointTargets* targets) {
  const GaitState& ref = sim.Reference();
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const auto unit = [](float a) { return std::isfinite(a) ? std::clamp<double>(a, -1.0, 1.0) : 0.0; };
    targets->q[i] = ref.q[i] + kActionPositionScale * unit(action[i]);
    targets->qd[i] = ref.qd[i] + kActionVelocityScale * unit(action[kJointCount + i]);
  }
}

void ReferenceTargets(const ExoSimulation& sim, JointTargets* targets) {
  targets->q = sim.Reference().q;
  targets->qd = sim.Reference().qd;
}

}  // namespace exo
