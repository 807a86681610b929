#include "core/sim/exo_environment.h"

#include <algorithm>
#include <cmath>

namespace exo {
namespace {

SimConfig WithStageFriction(SimConfig sim, const StageConfig& stage) {
  sim.friction = stage.friction;
  return sim;
}

}  // namespace

RewardTerms ComputeRewards(const ExoSimulation& sim, double previous_x) {
  RewardTerms r;
  double error = 0;
  for (std::size_t i = 0; i < kJointCount; ++i) error += std::abs(sim.JointAngle(i) - sim.Reference().q[i]);
  r.r_h = std::exp(-0.5 * error);
  r.r_f = 0.5 * (sim.PelvisPosition().x() - previous_x);
  const BalanceState& balance = sim.Balance();
  r.r_b = r.r_f > 0.005 && balance.balanced ? 1.0 : 0.0;
  const InteractionForceModel& f = sim.Interaction();
  const double fx = f.Magnitude(), fmax = f.FMax();
  r.r_s = fx < f.Config().f_min ? 1.0 : std::pow(std::max(0.0, (fmax - fx) / fmax), 3);
  return r;
}

ExoEnvironment::ExoEnvironment(ExoEnvironmentConfig config, std::shared_ptr<const ReferenceGait> gait)
    : config_(config),
      sim_(WithStageFriction(config.sim, config.stage), std::move(gait)),
      position_(config.learned_gait),
      admittance_(AdmittanceParams{}, config.learned_gait) {
  max_steps_ = static_cast<int>(std::lround(config_.episode_seconds / config_.sim.control_dt));
}

void ExoEnvironment::Reset(uint64_t seed, float* observation) {
  rng_.seed(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  const double phase = unit(rng_) < config_.reference_start_share ? unit(rng_) : 0.0;
  if (config_.assist_strength) sim_.SetAssistStrength(config_.assist_strength());
  driver_ = ExoDriver::kBdmg;
  if (config_.position_share + config_.admittance_share > 0) {
    const double u = unit(rng_);
    if (u < config_.position_share) {
      driver_ = ExoDriver::kPosition;
    } else if (u < config_.position_share + config_.admittance_share) {
      driver_ = ExoDriver::kAdmittance;
    }
  }
  admittance_.Reset();
  sim_.Reset(phase);
  steps_ = 0;
  heading_ = PelvisYaw();
  speed_ = sim_.Gait().Speed();
  Observe(observation);
}

double ExoEnvironment::PelvisYaw() const {
  const Eigen::Matrix3d r = sim_.PelvisRotation();
  return std::atan2(r(1, 0), r(0, 0));
}

bool ExoEnvironment::OffCourse() {
  const double a = config_.sim.control_dt / config_.course_filter_s;
  heading_ = std::remainder(heading_ + a * std::remainder(PelvisYaw() - heading_, 2 * M_PI), 2 * M_PI);
  speed_ += a * (sim_.PelvisVelocity().x() - speed_);
  return (config_.heading_limit_rad > 0 && std::abs(heading_) > config_.heading_limit_rad) ||
         (config_.min_speed_mps > 0 && speed_ < config_.min_speed_mps);
}

bool ExoEnvironment::OverSpeed() const {
  if (config_.exo_speed_limit_rad_s <= 0) return false;
  for (std::size_t j : kExoJointIndex) {
    if (std::abs(state_.qd[j]) > config_.exo_speed_limit_rad_s) return true;
  }
  return false;
}

void ExoEnvironment::Observe(float* observation) {
  sim_.FillState(&state_);
  BuildObservation(state_, sim_.Reference(), sim_.Phase(), observation);
  std::copy(observation, observation + kObservationSize, observation_.begin());
}

StepResult ExoEnvironment::Step(const float* action, float* observation) {
  // stage 4 (§5.2): with 3 % probability per step an interaction force starts on a random
  // segment, F_r uniform in ±f_max of that segment or ±interaction_max_n if smaller (then
  // clipped to the arc's range)
  if (config_.stage.force_init_probability > 0 && !sim_.Interaction().Active()) {
    std::uniform_real_distribution<double> unit(0, 1);
    if (unit(rng_) < config_.stage.force_init_probability) {
      const int leg = static_cast<int>(unit(rng_) * 4) % 4;
      double fmax = leg < 2 ? sim_.Interaction().Config().f_max_hip : sim_.Interaction().Config().f_max_knee;
      if (config_.interaction_max_n > 0) fmax = std::min(fmax, config_.interaction_max_n);
      sim_.Interaction().Start(sim_.Data(), static_cast<ForceLeg>(leg), (2 * unit(rng_) - 1) * fmax);
    }
  }
  const double previous_x = sim_.PelvisPosition().x();
  const double force_before = sim_.Interaction().Magnitude();
  const uint32_t ended_before = sim_.Interaction().EndedCount();
  ActionToTargets(sim_.Reference(), action, &targets_);
  KeepWearerAim(&targets_);
  if (driver_ != ExoDriver::kBdmg) {
    const ControlInput in{state_, sim_.Reference(), sim_.Phase(), observation_.data(),
                          config_.sim.control_dt};
    uint32_t flags = 0;
    Controller& driver = driver_ == ExoDriver::kPosition ? static_cast<Controller&>(position_)
                                                         : static_cast<Controller&>(admittance_);
    driver.Compute(in, &targets_, &flags);  // kHold only for a non-finite state: the sim ends it
  }
  const TickStatus status = sim_.Step(targets_);
  last_ = ComputeRewards(sim_, previous_x);
  if (config_.yield_shaping_n > 0) {
    const InteractionForceModel& f = sim_.Interaction();
    const bool timed_out = f.EndedCount() != ended_before && f.LastEnd() == InteractionEnd::kTimeout;
    if (!timed_out) last_.r_y = (force_before - f.Magnitude()) / config_.yield_shaping_n;
  }
  ++steps_;
  Observe(observation);
  StepResult result;
  result.terminated = status != TickStatus::kOk || OffCourse() || OverSpeed();
  result.reward = status == TickStatus::kNonFinite ? 0.0 : last_.Total(config_.stage);
  result.truncated = !result.terminated && steps_ >= max_steps_;
  if (status == TickStatus::kNonFinite) {
    for (std::size_t i = 0; i < kObservationSize; ++i) observation[i] = 0.0f;
  }
  return result;
}

}  // namespace exo
