#include "core/sim/interaction_force.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace exo {
namespace {

int RequireId(const mjModel* m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::runtime_error("model has no '" + name + "' needed by the interaction force");
  return id;
}

Eigen::Matrix3d BodyRotation(const mjData* d, int body) {
  return Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * body);
}

}  // namespace

InteractionForceModel::InteractionForceModel(const mjModel* m, InteractionForceConfig config)
    : config_(config) {
  const char* names[4][3] = {{"right_thigh_centre", "right_hip_y", "right_thigh"},
                             {"left_thigh_centre", "left_hip_y", "left_thigh"},
                             {"right_shank_centre", "right_knee_y", "right_shank"},
                             {"left_shank_centre", "left_knee_y", "left_shank"}};
  for (int i = 0; i < 4; ++i) {
    Segment& s = segments_[i];
    s.site = RequireId(m, mjOBJ_SITE, names[i][0]);
    s.joint = RequireId(m, mjOBJ_JOINT, names[i][1]);
    s.body = RequireId(m, mjOBJ_BODY, names[i][2]);
    s.parent_body = m->body_parentid[s.body];
    const bool thigh = i < 2;
    s.radius = thigh ? kThighCentreRadiusM : kShankCentreRadiusM;
    // x(θ) = -r sin θ: the extremes of x over the joint's arc (paper §5.2's θ_xmin, θ_xmax)
    s.theta_xmin = thigh ? 1.0 : 1.57;   // most extended thigh / most flexed shank: x minimal
    s.theta_xmax = thigh ? -1.57 : 0.0;  // most flexed thigh / straight shank: x maximal
  }
}

Eigen::Vector2d InteractionForceModel::SegmentCentre(const mjData* d, ForceLeg leg) const {
  const Segment& s = Seg(leg);
  const Eigen::Vector3d anchor(d->xanchor + 3 * s.joint);
  const Eigen::Vector3d site(d->site_xpos + 3 * s.site);
  const Eigen::Vector3d local = BodyRotation(d, s.parent_body).transpose() * (site - anchor);
  return {local.x(), local.z()};
}

Eigen::Vector3d InteractionForceModel::ArcTangentWorld(const mjData* d, ForceLeg leg) const {
  const Eigen::Vector2d p = SegmentCentre(d, leg);
  // tangent of the circle x^2 + z^2 = r^2 (z < 0) towards increasing x: (-z, x) normalised
  Eigen::Vector3d t(-p.y(), 0, p.x());
  if (t.x() < 0) t = -t;
  return BodyRotation(d, Seg(leg).parent_body) * t.normalized();
}

double InteractionForceModel::Start(const mjData* d, ForceLeg leg, double f_r) {
  if (leg == ForceLeg::kNone) return 0;
  const Segment& s = Seg(leg);
  const double k = config_.stiffness, r = s.radius;
  const Eigen::Vector2d p = SegmentCentre(d, leg);
  const double f_xmax = k * (-r * std::sin(s.theta_xmax) - p.x());
  const double f_xmin = k * (-r * std::sin(s.theta_xmin) - p.x());
  const double f_x = std::clamp(f_r, std::min(f_xmin, f_xmax), std::max(f_xmin, f_xmax));
  const double x_aim = std::clamp(p.x() + f_x / k, -r, r);
  aim_ = Eigen::Vector2d(x_aim, -std::sqrt(std::max(0.0, r * r - x_aim * x_aim)));
  leg_ = leg;
  elapsed_ = 0;
  push_sign_ = aim_.x() > p.x() ? 1 : aim_.x() < p.x() ? -1 : 0;
  local_force_ = Eigen::Vector3d(k * (aim_.x() - p.x()), 0, k * (aim_.y() - p.y()));
  return f_x;
}

void InteractionForceModel::Update(const mjData* d, double dt) {
  if (!Active()) return;
  const Eigen::Vector2d p = SegmentCentre(d, leg_);
  const double k = config_.stiffness;
  local_force_ = Eigen::Vector3d(k * (aim_.x() - p.x()), 0, k * (aim_.y() - p.y()));
  // the wearer pushes no harder than the segment's f_max (see the header)
  const double magnitude = local_force_.norm();
  if (magnitude > FMax()) local_force_ *= FMax() / magnitude;
  elapsed_ += dt;
  // reached: the segment got to the aim, or passed it between two updates (a swing of 3 rad/s
  // moves the thigh centre 3.6 mm per 5 ms physics step, more than f_min / k = 2.5 mm)
  if (push_sign_ * (aim_.x() - p.x()) <= 0) {
    End(InteractionEnd::kAimReached);
  } else if (magnitude < config_.f_min) {
    End(InteractionEnd::kBelowFMin);
  } else if (elapsed_ >= config_.timeout_s) {
    End(InteractionEnd::kTimeout);
  }
}

void InteractionForceModel::End(InteractionEnd why) {
  if (Active()) {
    ++ended_count_;
    last_end_ = why;
  }
  leg_ = ForceLeg::kNone;
  local_force_.setZero();
  elapsed_ = 0;
}

double InteractionForceModel::FMax() const {
  return (leg_ == ForceLeg::kRightShank || leg_ == ForceLeg::kLeftShank) ? config_.f_max_knee
                                                                         : config_.f_max_hip;
}

Eigen::Vector3d InteractionForceModel::Apply(mjData* d) const {
  if (!Active()) return Eigen::Vector3d::Zero();
  const Segment& s = Seg(leg_);
  const Eigen::Vector3d f = BodyRotation(d, s.parent_body) * local_force_;
  const Eigen::Vector3d point(d->site_xpos + 3 * s.site);
  const Eigen::Vector3d com(d->xipos + 3 * s.body);
  const Eigen::Vector3d torque = (point - com).cross(f);
  for (int k = 0; k < 3; ++k) {
    d->xfrc_applied[6 * s.body + k] += f[k];
    d->xfrc_applied[6 * s.body + 3 + k] += torque[k];
  }
  return f;
}

}  // namespace exo
