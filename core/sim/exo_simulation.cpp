#include "core/sim/exo_simulation.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace exo {
namespace {

// PD stiffness of the wearer's joints and the exo drives, N m/rad: DeepMimic's gains for its
// 45 kg character (resources/gait/humanoid3d_phase_rot_ctrl.txt) doubled for the 95 kg system;
// the matching kd is the joint damping in the MJCF. Wrists are light: 20 (explicit stiffness on
// a 0.56 kg hand is stable at 5 ms only below ~40).
double DefaultKp(std::string_view name) {
  if (name.starts_with("chest")) return 2000;
  if (name.starts_with("neck")) return 200;
  if (name.find("shoulder") != std::string_view::npos) return 800;
  if (name.find("elbow") != std::string_view::npos) return 600;
  if (name.find("wrist") != std::string_view::npos) return 20;
  if (name.find("ankle") != std::string_view::npos) return 800;
  return 1000;  // hips and knees
}

void Check(bool ok, const char* field, double value, const char* range) {
  if (!ok) {
    std::ostringstream s;
    s << "simulation setting " << field << " = " << value << " is out of range " << range;
    throw std::invalid_argument(s.str());
  }
}

}  // namespace

void SimConfig::Validate() const {
  Check(friction >= 0.05 && friction <= 3.0, "friction", friction, "[0.05, 3]");
  Check(body_weight_support >= 0 && body_weight_support <= 0.5, "body_weight_support",
        body_weight_support, "[0, 0.5] (share of body weight)");
  Check(control_dt >= 0.005 && control_dt <= 0.1, "control_dt", control_dt, "[0.005, 0.1] s");
  Check(fall_height_m > 0.1 && fall_height_m < 0.9, "fall_height_m", fall_height_m, "(0.1, 0.9) m");
  Check(assist.strength >= 0 && assist.strength <= 1, "assist.strength", assist.strength, "[0, 1]");
  Check(wearer.strength >= 0 && wearer.strength <= 1, "wearer.strength", wearer.strength,
        "[0, 1] (share of a healthy adult's hip and knee torque)");
  Check(wearer.body_mass_kg > 0, "wearer.body_mass_kg", wearer.body_mass_kg, "> 0");
  Check(drive.peak_torque_nm > 0, "drive.peak_torque_nm", drive.peak_torque_nm, "> 0");
  Check(drive.no_load_speed_rad_s > 0, "drive.no_load_speed_rad_s", drive.no_load_speed_rad_s, "> 0");
}

ExoSimulation::ExoSimulation(const SimConfig& config, std::shared_ptr<const ReferenceGait> gait)
    : config_(config),
      gait_(std::move(gait)),
      model_(LoadModel(config.model_path)),
      data_(MakeData(model_.get())),
      balance_(model_.get(), config.balance),
      interaction_(model_.get(), config.force) {
  config_.Validate();
  mjModel* m = model_.get();
  const double steps = config_.control_dt / m->opt.timestep;
  substeps_ = static_cast<int>(std::lround(steps));
  if (std::abs(steps - substeps_) > 1e-6 || substeps_ < 1) {
    throw std::invalid_argument("control_dt " + std::to_string(config_.control_dt) +
                                " s is not a multiple of the model timestep " +
                                std::to_string(m->opt.timestep) + " s");
  }
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const std::string name(kJointNames[i]);
    const int j = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    const int a = mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
    if (j < 0 || a < 0) {
      throw std::runtime_error("model '" + config_.model_path + "' has no joint/actuator '" + name + "'");
    }
    qpos_adr_[i] = m->jnt_qposadr[j];
    dof_adr_[i] = m->jnt_dofadr[j];
    actuator_[i] = a;
    kp_[i] = DefaultKp(name);
    kd_[i] = m->dof_damping[dof_adr_[i]];
    torque_limit_[i] = m->actuator_ctrlrange[2 * a + 1];
    if (IsExoJoint(i)) torque_limit_[i] = config_.drive.peak_torque_nm;
  }
  const char* segment_sites[5] = {"right_thigh_centre", "left_thigh_centre", "right_shank_centre",
                                  "left_shank_centre", "pelvis_imu"};
  for (int s = 0; s < 5; ++s) {
    segment_site_[s] = mj_name2id(m, mjOBJ_SITE, segment_sites[s]);
    if (segment_site_[s] < 0) throw std::runtime_error(std::string("model has no site ") + segment_sites[s]);
    segment_body_[s] = m->site_bodyid[segment_site_[s]];
  }
  pelvis_body_ = mj_name2id(m, mjOBJ_BODY, "pelvis");
  right_foot_body_ = mj_name2id(m, mjOBJ_BODY, "right_foot");
  const int left_foot = mj_name2id(m, mjOBJ_BODY, "left_foot");
  const int floor = mj_name2id(m, mjOBJ_GEOM, "floor");
  if (pelvis_body_ < 0 || right_foot_body_ < 0 || left_foot < 0 || floor < 0) {
    throw std::runtime_error("model '" + config_.model_path + "' lacks pelvis, feet or floor");
  }
  geom_is_foot_.resize(m->ngeom);
  for (int g = 0; g < m->ngeom; ++g) {
    geom_is_foot_[g] = m->geom_bodyid[g] == right_foot_body_ || m->geom_bodyid[g] == left_foot;
  }
  floor_geom_ = floor;
  SetFriction(config_.friction);
  total_mass_ = mj_getTotalmass(m);
  Reset(0.0);
}

void ExoSimulation::SetGains(std::size_t joint, double kp, double kd) {
  kp_[joint] = kp;
  kd_[joint] = kd;
  model_->dof_damping[dof_adr_[joint]] = kd;
}

void ExoSimulation::Reset(double phase) {
  mjModel* m = model_.get();
  mjData* d = data_.get();
  mj_resetData(m, d);
  phase0_ = WrapPhase(phase);
  time_ = 0;
  ticks_ = 0;
  reference_ = gait_->At(phase0_);
  const GaitState& r = reference_;
  d->qpos[0] = 0;
  d->qpos[1] = r.root_pos.y();
  d->qpos[2] = r.root_pos.z() + config_.initial_height_offset_m;
  d->qpos[3] = r.root_quat.w();
  d->qpos[4] = r.root_quat.x();
  d->qpos[5] = r.root_quat.y();
  d->qpos[6] = r.root_quat.z();
  // free joint velocity: linear in world, angular in the body frame
  const Eigen::Vector3d w_local = r.root_quat.conjugate() * r.root_angvel;
  for (int k = 0; k < 3; ++k) {
    d->qvel[k] = r.root_vel[k];
    d->qvel[3 + k] = w_local[k];
  }
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const int jid = m->dof_jntid[dof_adr_[i]];
    const double lo = m->jnt_range[2 * jid], hi = m->jnt_range[2 * jid + 1];
    d->qpos[qpos_adr_[i]] = std::clamp(r.q[i], lo, hi);
    d->qvel[dof_adr_[i]] = r.qd[i];
  }
  mj_forward(m, d);
  interaction_.Stop();
  for (ActivePush& p : pushes_) p.active = false;
  applied_force_.setZero();
  wearer_torque_.fill(0.0);
  balance_.Reset();
  balance_.Update(m, d, applied_force_);
  scheduler_.Reset(protocol_seed_);
  fired_count_ = 0;
  perturbed_tick_ = false;
  fallen_ = false;
  touchdowns_.Reset();
}

void ExoSimulation::SetProtocol(const Protocol& protocol, uint64_t seed) {
  scheduler_ = PerturbationScheduler(protocol);
  protocol_seed_ = seed;
  scheduler_.Reset(seed);
}

void ExoSimulation::SetWearerStrength(double strength) {
  Check(strength >= 0 && strength <= 1, "wearer.strength", strength, "[0, 1]");
  config_.wearer.strength = strength;
}

void ExoSimulation::ComputeTorques(const JointTargets& t) {
  mjData* d = data_.get();
  // the wearer's own muscles on the shared joints, in parallel with the drives
  const WearerMuscles& w = config_.wearer;
  const bool wearer_acts = t.has_wearer_aim && w.strength > 0;
  const double w_limit = w.TorqueLimitNm();
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    const std::size_t i = kExoJointIndex[e];
    const double q = d->qpos[qpos_adr_[i]], qd = d->qvel[dof_adr_[i]];
    wearer_torque_[e] =
        wearer_acts ? std::clamp(w.strength * (w.stiffness_nm_per_rad * (t.wearer_q[e] - q) +
                                               w.damping_nms_per_rad * (t.wearer_qd[e] - qd)),
                                 -w_limit, w_limit)
                    : 0.0;
    d->qfrc_applied[dof_adr_[i]] = wearer_torque_[e];
  }
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const double q = d->qpos[qpos_adr_[i]], qd = d->qvel[dof_adr_[i]];
    // -kd qd is the joint damping (MuJoCo, implicit: stable at 5 ms for light segments and
    // against joint limits); kd * target velocity is feed-forward
    if (!IsExoJoint(i)) {
      d->ctrl[actuator_[i]] = std::clamp(kp_[i] * (t.q[i] - q) + kd_[i] * t.qd[i], -torque_limit_[i],
                                         torque_limit_[i]);
      continue;
    }
    // An exo drive's damping is the motor's own torque: the whole PD law shares the peak torque
    // and the torque-speed line. MuJoCo's damping alone would brake a 6 rad/s swing knee with
    // 600 N m that the 150 N m drive could never overcome. The motor therefore commands the
    // clipped PD torque plus kd qd, which the implicit damping takes away again.
    double limit = torque_limit_[i];
    const double tau = kp_[i] * (t.q[i] - q) + kd_[i] * (t.qd[i] - qd);
    if (tau * qd > 0) limit *= std::max(0.0, 1.0 - std::abs(qd) / config_.drive.no_load_speed_rad_s);
    drive_torque_[i] = std::clamp(tau, -limit, limit);
    d->ctrl[actuator_[i]] = drive_torque_[i] + kd_[i] * qd;
  }
}

void ExoSimulation::ApplyExternalForces() {
  mjData* d = data_.get();
  std::fill(d->xfrc_applied, d->xfrc_applied + 6 * model_->nbody, 0.0);
  applied_force_ = interaction_.Apply(d);
  for (const ActivePush& p : pushes_) {
    if (!p.active) continue;
    const Eigen::Vector3d point(d->site_xpos + 3 * p.site), com(d->xipos + 3 * p.body);
    const Eigen::Vector3d torque = (point - com).cross(p.force);
    for (int k = 0; k < 3; ++k) {
      d->xfrc_applied[6 * p.body + k] += p.force[k];
      d->xfrc_applied[6 * p.body + 3 + k] += torque[k];
    }
    applied_force_ += p.force;
  }
  if (config_.assist.strength > 0) ApplyAssist();
  if (config_.body_weight_support > 0) {
    const double lift = config_.body_weight_support * total_mass_ * -model_->opt.gravity[2];
    d->xfrc_applied[6 * pelvis_body_ + 2] += lift;
    applied_force_.z() += lift;
  }
}

void ExoSimulation::SetFriction(double friction) {
  Check(friction >= 0.05 && friction <= 3.0, "friction", friction, "[0.05, 3]");
  config_.friction = friction;
  model_->geom_friction[3 * floor_geom_] = friction;
}

void ExoSimulation::SetAssistStrength(double strength) {
  Check(strength >= 0 && strength <= 1, "assist.strength", strength, "[0, 1]");
  config_.assist.strength = strength;
}

void ExoSimulation::ApplyAssist() {
  // wrench on the pelvis, world frame; not part of applied_force_ (a training aid, not a push)
  const mjData* d = data_.get();
  const TrainingAssist& a = config_.assist;
  const Eigen::Quaterniond q(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6]);
  Eigen::Quaterniond e = reference_.root_quat * q.conjugate();
  if (e.w() < 0) e.coeffs() *= -1;  // the shorter way round (angle ≤ π)
  const Eigen::AngleAxisd error(e);
  const Eigen::Vector3d omega = q * Eigen::Vector3d(d->qvel + 3);  // body → world
  const Eigen::Vector3d torque = a.strength * (a.orientation_nm_per_rad * error.angle() * error.axis() -
                                               a.angular_damping_nms * (omega - reference_.root_angvel));
  Eigen::Vector3d force = -a.strength * a.velocity_damping_ns_per_m * (Eigen::Vector3d(d->qvel) - reference_.root_vel);
  force.z() = 0;
  for (int k = 0; k < 3; ++k) {
    data_->xfrc_applied[6 * pelvis_body_ + k] += force[k];
    data_->xfrc_applied[6 * pelvis_body_ + 3 + k] += torque[k];
  }
}

void ExoSimulation::StartFiredEvents() {
  for (std::size_t k = 0; k < fired_count_; ++k) {
    const ResolvedPerturbation& r = scheduler_.Events()[fired_[k]];
    const int s = static_cast<int>(r.segment);
    if (r.event.kind == PerturbationKind::kInteraction) {
      const auto leg = static_cast<ForceLeg>(s);
      const double sign = r.event.direction.dot(interaction_.ArcTangentWorld(data_.get(), leg)) >= 0 ? 1 : -1;
      interaction_.Start(data_.get(), leg, sign * r.magnitude_n);
    } else {
      ActivePush& p = pushes_[fired_[k]];
      p.body = segment_body_[s];
      p.site = segment_site_[s];
      p.force = r.magnitude_n * r.event.direction;
      p.until_s = r.event.duration_s < 0 ? -1 : time_ + r.event.duration_s;
      p.active = true;
    }
  }
}

TickStatus ExoSimulation::Step(const JointTargets& targets) {
  mjModel* m = model_.get();
  mjData* d = data_.get();
  fired_count_ = scheduler_.Empty() ? 0 : scheduler_.Update(time_, Cycles(), ExoFlexion(), fired_);
  StartFiredEvents();
  // before the substeps: an interaction that reaches its aim within this tick still acted in it
  perturbed_tick_ = PushActive() || interaction_.Active();
  for (int s = 0; s < substeps_; ++s) {
    ComputeTorques(targets);
    ApplyExternalForces();
    mj_step(m, d);
    // the strap is a spring: its force follows the segment at the physics rate, not the
    // control rate (held for 20 ms, it lagged a swinging thigh by up to 14 mm, 56 N)
    interaction_.Update(d, m->opt.timestep);
  }
  time_ = static_cast<double>(++ticks_) * config_.control_dt;
  for (ActivePush& p : pushes_) {
    if (p.active && p.until_s >= 0 && time_ >= p.until_s) p.active = false;
  }
  reference_ = gait_->At(Cycles());
  // forces of the last substep are what acted on the state just computed
  balance_.Update(m, d, applied_force_);
  for (int i = 0; i < m->nq; ++i) {
    if (!std::isfinite(d->qpos[i])) return TickStatus::kNonFinite;
  }
  UpdateFallAndTouchdown();
  return fallen_ ? TickStatus::kFallen : TickStatus::kOk;
}

void ExoSimulation::UpdateFallAndTouchdown() {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  bool right_loaded = false;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int g = m->geom_bodyid[c.geom1] == 0 ? c.geom2 : c.geom1;
    if (m->geom_bodyid[c.geom1] != 0 && m->geom_bodyid[c.geom2] != 0) continue;
    if (!geom_is_foot_[g]) fallen_ = true;
    if (m->geom_bodyid[g] == right_foot_body_) right_loaded = true;
  }
  touchdowns_.Update(right_loaded, time_);
  if (d->qpos[2] < config_.fall_height_m) fallen_ = true;
}

bool ExoSimulation::PushActive() const {
  return std::any_of(pushes_.begin(), pushes_.end(), [](const ActivePush& p) { return p.active; });
}

void ExoSimulation::ReleasePerturbations() {
  for (ActivePush& p : pushes_) {
    if (p.until_s < 0) p.active = false;
  }
  interaction_.Stop();
}

std::array<double, kExoJointCount> ExoSimulation::ExoAngles() const {
  std::array<double, kExoJointCount> a;
  for (std::size_t e = 0; e < kExoJointCount; ++e) a[e] = JointAngle(kExoJointIndex[e]);
  return a;
}

std::array<double, kExoJointCount> ExoSimulation::ExoFlexion() const {
  std::array<double, kExoJointCount> a = ExoAngles();
  for (std::size_t e = 0; e < kExoJointCount; ++e) a[e] = ClinicalFlexion(static_cast<ExoJoint>(e), a[e]);
  return a;
}

Eigen::Vector3d ExoSimulation::PelvisPosition() const { return Eigen::Vector3d(data_->qpos); }
Eigen::Vector3d ExoSimulation::PelvisVelocity() const { return Eigen::Vector3d(data_->qvel); }
Eigen::Vector3d ExoSimulation::PelvisAngularVelocity() const { return Eigen::Vector3d(data_->qvel + 3); }
Eigen::Matrix3d ExoSimulation::PelvisRotation() const {
  return Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(data_->xmat + 9 * pelvis_body_);
}

}  // namespace exo

namespace exo {

void ExoSimulation::FillState(RobotState* s) const {
  s->time_s = time_;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    s->q[i] = JointAngle(i);
    s->qd[i] = JointVelocity(i);
  }
  s->pelvis_pos = PelvisPosition();
  s->pelvis_vel = PelvisVelocity();
  s->pelvis_gyro = PelvisAngularVelocity();
  s->pelvis_rot = PelvisRotation();
  const BalanceState& b = Balance();
  s->zmp = b.zmp;
  s->cop = b.sole_cop;
  s->support = b.support;
  s->support_centre = b.support_centre;
  s->zmp_support_scale = b.support_scale;
  s->cop_support_scale = b.cop_support_scale;
  s->zmp_margin_m = b.zmp_margin;
  s->xcom_margin_m = b.xcom_margin;
  s->xcom = b.xcom;
  s->zmp_inside = b.zmp_inside;
  s->balanced = b.balanced;
  s->force_local = interaction_.LocalForce();
  s->force_n = interaction_.Magnitude();
  s->force_f_max = interaction_.FMax();
  s->force_leg = interaction_.Leg();
  s->perturbed = perturbed_tick_;
  s->fallen = fallen_;
  s->touchdowns = touchdowns_.Count();
  s->wearer_torque_nm = wearer_torque_;
}

}  // namespace exo
