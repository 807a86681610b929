#pragma once
// The BDMG's training environment (paper §2): ExoSimulation + the observation/action spec of
// core/control/observation.h + the rewards of §2.2 weighted per curriculum stage.

#include <functional>
#include <memory>
#include <random>

#include "core/control/admittance_controller.h"
#include "core/sim/curriculum.h"
#include "core/sim/environment.h"
#include "core/sim/exo_simulation.h"
#include "core/control/observation.h"

namespace exo {

/// The four reward terms of one step (§2.2, DESIGN.md "Rewards").
struct RewardTerms {
  double r_h = 0;  ///< exp(-0.5 Σ|q_i - q̂_i|) over the 30 joints
  double r_f = 0;  ///< 0.5 (x_t - x_{t-1}), pelvis x, m
  double r_b = 0;  ///< 1 if b = 1 and r_f > 0.005 (pelvis faster than 0.5 m/s at 50 Hz)
  double r_s = 0;  ///< 1 if f_x < f_min else ((f_max - f_x)/f_max)^3
  /// Training only, not in the paper: (f_x before the step - f_x after it) / yield_shaping_n
  /// while an interaction lasts (ExoEnvironmentConfig::yield_shaping_n); 0 when off.
  double r_y = 0;
  /// Weighted sum of a stage (Table 2), plus r_y unweighted (its scale is yield_shaping_n).
  double Total(const StageConfig& s) const {
    return s.w_h * r_h + s.w_f * r_f + s.w_b * r_b + s.w_s * r_s + r_y;
  }
};

/// Computes the reward terms after a step; `previous_x` is the pelvis x before it.
RewardTerms ComputeRewards(const ExoSimulation& sim, double previous_x);

/// What drives the exoskeleton's four joints in a training episode. The policy's own outputs
/// for those joints are then the wearer's aim (its own hip and knee torque, WearerMuscles).
enum class ExoDriver { kBdmg, kPosition, kAdmittance };

/// Settings of the environment.
struct ExoEnvironmentConfig {
  SimConfig sim;                 ///< friction is overridden by the stage
  StageConfig stage = Stage(1);
  double episode_seconds = 20;   ///< DeepMimic's episode length
  double reference_start_share = 1.0;  ///< share of episodes starting at a random phase (RSI)
  /// Training assist strength for the next episode, read at every Reset (empty: none). The
  /// trainer fades it over a stage (StageConfig::assist_from/to); it changes only between
  /// iterations, so rollouts stay deterministic.
  std::function<double()> assist_strength;
  /// Training only: the course the walk must keep, or the episode ends as a fall does. The
  /// walking heading and speed are the pelvis yaw and +x velocity low-passed over
  /// course_filter_s (the pelvis swings ±0.4 rad within a step); they start at the reset's yaw
  /// and at the reference's speed. Not in the paper: its r_f is 0.4 % of the return, too weak
  /// to hold a heading (an unlimited policy walks in curves), and its progress reward r_b
  /// needed b = 1, which the walk rarely had while b was ZMP-based (docs/decisions/
  /// balance-flag.md), so a stage-4 policy learned to step in place under the interaction forces.
  double heading_limit_rad = 0;  ///< end beyond ±this heading about +x, rad; 0 = off
  double min_speed_mps = 0;      ///< end below this walking speed along +x, m/s; 0 = off
  double course_filter_s = 1.0;  ///< time constant of the walking heading and speed, s
  /// Training only: shares of episodes in which position control (position_share) or admittance
  /// control (admittance_share) drives the exoskeleton's four joints on `learned_gait`, whatever
  /// the policy commands for them; the rest the BDMG's own outputs drive. The policy is the
  /// wearer model under every controller (DESIGN "The wearer"), so it must keep its balance
  /// when the exoskeleton does not follow it. Not in the paper; 0 = off.
  double position_share = 0;
  double admittance_share = 0;
  /// The trajectory of the position- and admittance-driven episodes; null: the reference clip.
  std::shared_ptr<const ExoTrajectory> learned_gait;
  /// Training only: the stage-4 interaction forces' initial F_r is uniform in ±min(this, the
  /// segment's f_max), N; 0 = ±f_max (§5.2 says "random" and no more). Smaller pushes are
  /// where yielding pays: from 150 N up r_s is at most 0.125 whatever the policy does.
  double interaction_max_n = 0;
  /// Training only: the force scale of the yield reward r_y, N; 0 = off. r_y pays for every
  /// newton the interaction force drops within a control step and charges for every newton it
  /// grows, so over one interaction it sums to (F at the start - F at the end) / this, and to
  /// F_start / this when the leg reaches the wearer's aim. A timed-out interaction pays
  /// nothing for its drop to 0. Not in the paper: its r_s pays for the force's size only, flat
  /// at 1 below f_min and nearly flat near f_max, and two stage-4 runs on spec v4 did not learn
  /// to use the force's direction (docs/decisions/observation-spec.md, model card).
  double yield_shaping_n = 0;
  /// Training only: the episode ends, as a fall does, when an exo joint's measured speed is
  /// above this after a control step, rad/s; 0 = off. A session's safety supervisor stops at
  /// SafetyLimits::speed_max (8 rad/s, the drives' no-load speed), which training never saw:
  /// the session-9 policy's swing knee passed it in 2-12 % of 20 s walks, mostly 0.24 s after a
  /// start in early swing (model card).
  double exo_speed_limit_rad_s = 0;
};

/// Environment implementation; one per rollout worker thread.
class ExoEnvironment final : public Environment {
 public:
  ExoEnvironment(ExoEnvironmentConfig config, std::shared_ptr<const ReferenceGait> gait);
  std::size_t ObservationSize() const override { return kObservationSize; }
  std::size_t ActionSize() const override { return kActionSize; }
  void Reset(uint64_t seed, float* observation) override;
  StepResult Step(const float* action, float* observation) override;

  /// Reward terms of the last step.
  const RewardTerms& LastRewards() const { return last_; }
  ExoSimulation& Simulation() { return sim_; }
  /// What drives this episode's exo joints (position_share, admittance_share).
  ExoDriver Driver() const { return driver_; }

 private:
  void Observe(float* observation);
  double PelvisYaw() const;
  bool OffCourse();  // updates heading_ and speed_; true when either is beyond its limit
  bool OverSpeed() const;  // an exo joint faster than exo_speed_limit_rad_s (state_ after Observe)

  ExoEnvironmentConfig config_;
  ExoSimulation sim_;
  std::mt19937_64 rng_;
  JointTargets targets_;
  RobotState state_;
  RewardTerms last_;
  int steps_ = 0, max_steps_ = 0;
  double heading_ = 0, speed_ = 0;  // walking heading (rad) and speed (m/s)
  ExoDriver driver_ = ExoDriver::kBdmg;
  PositionController position_;
  AdmittanceController admittance_;
  std::array<float, kObservationSize> observation_{};  // the last observation, for ControlInput
};

}  // namespace exo
