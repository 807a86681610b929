#include "core/control/recognizer_input.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace exo {
namespace {

// hip_y / knee_y of each ForceLeg segment (core/gait/joints.h)
constexpr std::array<std::size_t, 4> kSegmentJoint = {17, 24, 19, 26};

}  // namespace

std::array<double, 8> SegmentCentresFromAngles(const std::array<double, kJointCount>& q) noexcept {
  std::array<double, 8> c{};
  for (int s = 0; s < 4; ++s) {
    const double r = s < 2 ? kThighCentreRadiusM : kShankCentreRadiusM;
    const double theta = q[kSegmentJoint[static_cast<std::size_t>(s)]];
    c[2 * s] = -r * std::sin(theta);
    c[2 * s + 1] = -r * std::cos(theta);
  }
  return c;
}

double StrapForceAtCommand(const RecognizerInput& in, const double* command) noexcept {
  if (in.force_leg == ForceLeg::kNone) return 0.0;
  const auto s = static_cast<std::size_t>(in.force_leg);  // ForceLeg order = ExoJoint order
  const double r = s < 2 ? kThighCentreRadiusM : kShankCentreRadiusM;
  const double aim_x = in.segment_centre[2 * s] + in.force[0] / kStrapStiffnessNPerM;
  const double aim_z = in.segment_centre[2 * s + 1] + in.force[2] / kStrapStiffnessNPerM;
  const double dx = aim_x + r * std::sin(command[s]), dz = aim_z + r * std::cos(command[s]);
  return kStrapStiffnessNPerM * std::sqrt(dx * dx + dz * dz);
}

double StrapForceAhead(const RecognizerInput& in, double dt_s) noexcept {
  if (in.force_leg == ForceLeg::kNone) return 0.0;
  const auto s = static_cast<std::size_t>(in.force_leg);  // ForceLeg order = ExoJoint order
  const double r = s < 2 ? kThighCentreRadiusM : kShankCentreRadiusM;
  const double theta = in.q[kExoJointIndex[s]];
  const double ahead = theta + in.exo_qd[s] * dt_s;
  // centre (x, z) = (−r sin θ, −r cos θ): the displacement from θ to θ + θ̇ dt
  const double dx = -r * (std::sin(ahead) - std::sin(theta));
  const double dz = -r * (std::cos(ahead) - std::cos(theta));
  const double fx = in.force[0] - kStrapStiffnessNPerM * dx;
  const double fz = in.force[2] - kStrapStiffnessNPerM * dz;
  if (fx * in.force[0] <= 0) return 0.0;  // the centre reached or passed the aim
  const double f = std::sqrt(fx * fx + fz * fz);
  if (f < kFMinN) return 0.0;
  return std::min(f, SegmentFMaxN(in.force_leg));
}

void FillRecognizerInput(const RobotState& s, const std::array<double, kExoJointCount>& command,
                         const ReferenceGait& gait, RecognizerInput* out) noexcept {
  // same frame as the BDMG's observation (core/control/observation.cpp): relative to the
  // pelvis, yaw removed, so that the features do not depend on where on the floor one walks
  const Eigen::Matrix3d& rot = s.pelvis_rot;
  const double yaw = std::atan2(rot(1, 0), rot(0, 0));
  const Eigen::Matrix2d heading = Eigen::Rotation2Dd(-yaw).toRotationMatrix();
  const Eigen::Vector2d pelvis = s.pelvis_pos.head<2>();
  const Eigen::Vector2d zmp = heading * (s.zmp - pelvis);
  out->zmp = {std::clamp(zmp.x(), -1.0, 1.0), std::clamp(zmp.y(), -1.0, 1.0)};
  if (s.support.size() > 0) {
    const Eigen::Vector2d c = heading * (s.support_centre - pelvis);
    out->support_centre = {c.x(), c.y()};
  } else {
    out->support_centre = {0.0, 0.0};
  }
  const Eigen::Vector2d xcom = heading * (s.xcom - pelvis);
  out->xcom = {std::clamp(xcom.x(), -1.0, 1.0), std::clamp(xcom.y(), -1.0, 1.0)};
  out->xcom_margin = std::clamp(s.xcom_margin_m, -1.0, 1.0);  // -inf (no support) -> -1
  out->balanced = s.balanced;
  out->hull_points = static_cast<int>(s.support.size());
  out->q = s.q;
  out->force = {s.force_local.x(), s.force_local.y(), s.force_local.z()};
  out->force_leg = s.force_leg;
  out->segment_centre = SegmentCentresFromAngles(s.q);
  for (std::size_t e = 0; e < kExoJointCount; ++e) out->exo_qd[e] = s.qd[kExoJointIndex[e]];
  out->command = command;
  std::array<double, kExoJointCount> exo_q;
  for (std::size_t e = 0; e < kExoJointCount; ++e) exo_q[e] = s.q[kExoJointIndex[e]];
  const NearestGaitPoint y = gait.NearestPoint(exo_q);
  out->nearest = y.q;
  out->nearest_qd = y.qd;
  out->force_f_max = s.force_leg == ForceLeg::kNone ? SegmentFMaxN(ForceLeg::kNone) : s.force_f_max;
}

namespace {

float* WriteBalanceState(const RecognizerInput& in, float* o) {
  *o++ = static_cast<float>(in.zmp[0]);
  *o++ = static_cast<float>(in.zmp[1]);
  *o++ = static_cast<float>(in.support_centre[0]);
  *o++ = static_cast<float>(in.support_centre[1]);
  *o++ = static_cast<float>(in.xcom[0]);
  *o++ = static_cast<float>(in.xcom[1]);
  *o++ = static_cast<float>(in.xcom_margin);
  *o++ = in.balanced ? 1.0f : 0.0f;
  *o++ = static_cast<float>(in.hull_points);
  for (double q : in.q) *o++ = static_cast<float>(q);
  return o;
}

float* WriteComplianceState(const RecognizerInput& in, float* o) {
  for (double f : in.force) *o++ = static_cast<float>(f);
  for (int k = 0; k < 4; ++k) *o++ = static_cast<int>(in.force_leg) == k ? 1.0f : 0.0f;
  for (double c : in.segment_centre) *o++ = static_cast<float>(c);
  return o;
}

float* WriteComplianceMotion(const RecognizerInput& in, float* o) {
  *o++ = static_cast<float>(std::sqrt(in.force[0] * in.force[0] + in.force[1] * in.force[1] +
                                      in.force[2] * in.force[2]));
  for (double qd : in.exo_qd) *o++ = static_cast<float>(qd);
  *o++ = static_cast<float>(StrapForceAhead(in, kStrapForceAheadS));
  return o;
}

float* WriteExo(const std::array<double, kExoJointCount>& v, float* o) {
  for (double x : v) *o++ = static_cast<float>(x);
  return o;
}

}  // namespace

void BalanceFeatures(const RecognizerInput& in, float* out) noexcept {
  WriteExo(in.command, WriteBalanceState(in, out));
}

void ComplianceFeatures(const RecognizerInput& in, float* out) noexcept {
  WriteExo(in.command, WriteComplianceMotion(in, WriteComplianceState(in, out)));
}

void CorrectorFeatures(const RecognizerInput& in, float* out) noexcept {
  float* o = WriteComplianceState(in, WriteBalanceState(in, out));
  WriteExo(in.nearest, WriteExo(in.command, o));
}

double ComplianceReward(double force_n, double f_max) noexcept {
  if (force_n < kFMinN) return 1.0;
  const double x = std::max(0.0, (f_max - force_n) / f_max);
  return x * x * x;
}

}  // namespace exo
