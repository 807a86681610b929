#include "core/control/admittance_controller.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace exo {
namespace {

constexpr std::size_t Idx(ExoJoint j) { return static_cast<std::size_t>(j); }

void RequirePositive(double v, const char* field) {
  if (!(std::isfinite(v) && v > 0)) {
    std::ostringstream s;
    s << "admittance parameter " << field << " = " << v << " must be finite and > 0";
    throw std::invalid_argument(s.str());
  }
}

// torque about +y of force (fx, fz) at the centre of a segment of radius r at angle theta
double SegmentTorque(double r, double theta, double fx, double fz) {
  return -r * std::cos(theta) * fx + r * std::sin(theta) * fz;
}

}  // namespace

void AdmittanceParams::Validate() const {
  RequirePositive(mass, "mass");
  RequirePositive(damping, "damping");
  RequirePositive(stiffness, "stiffness");
  RequirePositive(max_offset_rad, "max_offset_rad");
  RequirePositive(thigh_radius_m, "thigh_radius_m");
  RequirePositive(shank_radius_m, "shank_radius_m");
  RequirePositive(thigh_length_m, "thigh_length_m");
}

std::array<double, kExoJointCount> InteractionTorques(const RobotState& s,
                                                      const AdmittanceParams& p) noexcept {
  std::array<double, kExoJointCount> tau{};
  const double fx = s.force_local.x(), fz = s.force_local.z();
  switch (s.force_leg) {
    case ForceLeg::kNone:
      break;
    case ForceLeg::kRightThigh:
    case ForceLeg::kLeftThigh: {
      const ExoJoint hip =
          s.force_leg == ForceLeg::kRightThigh ? ExoJoint::kRightHip : ExoJoint::kLeftHip;
      tau[Idx(hip)] = SegmentTorque(p.thigh_radius_m, s.q[kExoJointIndex[Idx(hip)]], fx, fz);
      break;
    }
    case ForceLeg::kRightShank:
    case ForceLeg::kLeftShank: {
      const bool right = s.force_leg == ForceLeg::kRightShank;
      const ExoJoint hip = right ? ExoJoint::kRightHip : ExoJoint::kLeftHip;
      const ExoJoint knee = right ? ExoJoint::kRightKnee : ExoJoint::kLeftKnee;
      const double knee_tau =
          SegmentTorque(p.shank_radius_m, s.q[kExoJointIndex[Idx(knee)]], fx, fz);
      tau[Idx(knee)] = knee_tau;
      // shank centre at (p_x, p_z - L) from the hip in the thigh frame: adds -L F_x
      tau[Idx(hip)] = knee_tau - p.thigh_length_m * fx;
      break;
    }
  }
  return tau;
}

AdmittanceController::AdmittanceController(AdmittanceParams params,
                                           std::shared_ptr<const ExoTrajectory> trajectory)
    : params_(params), trajectory_(std::move(trajectory)) {
  params_.Validate();
}

void AdmittanceController::Reset() {
  offset_.fill(0);
  velocity_.fill(0);
}

ControlStatus AdmittanceController::Compute(const ControlInput& in, JointTargets* targets,
                                            uint32_t* flags) noexcept {
  *flags = 0;
  const std::array<double, kExoJointCount> tau = InteractionTorques(in.state, params_);
  const double dt = in.dt, m = params_.mass, b = params_.damping, k = params_.stiffness;
  std::array<double, kExoJointCount> offset = offset_, velocity = velocity_;
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    // velocity-implicit Euler of M a + B v + K x = tau (see the header)
    double v = (velocity[e] + dt * (tau[e] - k * offset[e]) / m) / (1 + dt * b / m + dt * dt * k / m);
    double x = offset[e] + dt * v;
    if (std::abs(x) > params_.max_offset_rad) {
      x = std::copysign(params_.max_offset_rad, x);
      v = 0;
    }
    offset[e] = x;
    velocity[e] = v;
  }
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    if (!std::isfinite(offset[e]) || !std::isfinite(velocity[e])) return ControlStatus::kHold;
  }
  offset_ = offset;
  velocity_ = velocity;
  ExoTrajectoryTargets(trajectory_.get(), in, targets);
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    const std::size_t j = kExoJointIndex[e];
    targets->q[j] += offset_[e];
    targets->qd[j] += velocity_[e];
  }
  return ControlStatus::kOk;
}

}  // namespace exo
