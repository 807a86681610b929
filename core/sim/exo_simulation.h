#pragma once
// The human-exoskeleton system in MuJoCo: PD servos on all 30 joints, the exoskeleton drives'
// limits, external forces (interaction force, perturbations, body-weight support), balance
// and fall detection. The physics that every controller and the RL environment share.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/control/robot_state.h"
#include "core/control/touchdown_counter.h"
#include "core/gait/reference_gait.h"
#include "core/sim/balance.h"
#include "core/sim/interaction_force.h"
#include "core/sim/mujoco_handles.h"
#include "core/sim/protocol.h"

namespace exo {

/// The wearer's body mass in the model (paper Table 8, the human rows), kg; the exoskeleton
/// adds 21 kg.
inline constexpr double kTable8HumanMassKg = 74.25;

/// Limits of one exoskeleton drive (hip_y and knee_y): a harmonic-drive joint actuator of the
/// class used in research exoskeletons. Torque falls linearly to 0 at the no-load speed when
/// the motor drives in the direction of motion; braking has the full torque.
struct ExoDriveLimits {
  double peak_torque_nm = 150;    ///< N m at the joint
  double no_load_speed_rad_s = 8;  ///< rad/s at the joint
};

/// A training aid, never used in sessions or evaluation (strength 0): a "virtual assistant"
/// (Yu, Turk & Liu 2018, curriculum learning of locomotion) that pulls the pelvis towards the
/// reference orientation and velocity with a spring-damper wrench, faded out during training so
/// that the policy learns to walk before it must learn to balance alone (model card).
struct TrainingAssist {
  double strength = 0;             ///< 0 off … 1 full gains below
  double orientation_nm_per_rad = 1500;   ///< pelvis orientation error → torque
  double angular_damping_nms = 300;       ///< pelvis angular velocity error → torque
  double velocity_damping_ns_per_m = 400; ///< horizontal pelvis velocity error → force
};

/// The wearer's own hip and knee muscles on the four shared joints: a PD toward the wearer's
/// aim (JointTargets::wearer_q, the wearer model's targets for those joints) in parallel with
/// the exoskeleton's drives, bounded by a torque limit. Its size is `strength`, the share of a
/// healthy adult's hip and knee torque in walking: about 1 N m per kg of body mass at hip and
/// knee (Winter, Biomechanics and Motor Control of Human Movement, 4th ed. 2009, ch. 5: peak
/// sagittal moments of normal gait). 0 is the passive patient whom the exoskeleton carries
/// alone (Luo et al., JNER 2023). Stiffness and limit scale with strength. The strap (§5.2) is
/// the coupling through which this torque reaches the exoskeleton: the cuffs measure it over
/// the segment's lever (WearerCuffForce).
struct WearerMuscles {
  double strength = 1.0;                   ///< share of a healthy adult's torque, [0, 1]
  double stiffness_nm_per_rad = 540;       ///< PD stiffness at full strength, N m/rad
  double damping_nms_per_rad = 54;         ///< PD damping at full strength, N m s/rad
  double torque_per_kg_nm = 1.0;           ///< torque limit at full strength, N m per kg
  double body_mass_kg = kTable8HumanMassKg;  ///< the wearer's body mass, kg (not the exo's)

  /// Torque limit at this strength, N m.
  double TorqueLimitNm() const { return strength * torque_per_kg_nm * body_mass_kg; }
};

/// Simulation settings. Rates: physics step from the MJCF (5 ms), control step control_dt.
struct SimConfig {
  std::string model_path = DefaultModelPath();
  /// ground sliding friction. Default: the curriculum's stages 3-4 (Table 10), the ground the
  /// shipped BDMG was trained on; it falls far more often at 1.0 (models/bdmg/MODEL_CARD.md)
  double friction = 1.7;
  double body_weight_support = 0.0;  ///< harness: upward force at the pelvis, share of m g, [0, 0.5]
  double control_dt = 0.02;          ///< control period, s (50 Hz); a multiple of the timestep
  double fall_height_m = 0.55;       ///< pelvis below this height is a fall
  double initial_height_offset_m = 0.01;  ///< lift at reset so no foot starts in the floor
  ExoDriveLimits drive;
  InteractionForceConfig force;
  BalanceConfig balance;
  TrainingAssist assist;
  WearerMuscles wearer;

  /// Throws std::invalid_argument naming the field, value and range if a value is out of range.
  void Validate() const;
};

/// Status of one control step.
enum class TickStatus { kOk, kFallen, kNonFinite };

/// One simulated human-exoskeleton system. Not thread-safe: one thread steps it. Step() does
/// not allocate.
class ExoSimulation {
 public:
  /// Loads the model and prepares ids. Throws std::runtime_error / std::invalid_argument.
  ExoSimulation(const SimConfig& config, std::shared_ptr<const ReferenceGait> gait);

  /// Reference-state initialisation: the clip's pose and velocity at `phase`, pelvis at x = 0.
  void Reset(double phase);
  /// Installs a perturbation protocol (a copy) and draws its random choices from `seed`; every
  /// later Reset re-arms it with the same draws.
  void SetProtocol(const Protocol& protocol, uint64_t seed);
  /// Advances one control period with PD servos towards `targets`.
  TickStatus Step(const JointTargets& targets);

  /// Gains of joint i (model order): kp in N m/rad, kd in N m s/rad. kd is the MJCF's joint
  /// damping (integrated implicitly); for the exo drives it counts inside the torque limits.
  void SetGains(std::size_t joint, double kp, double kd);
  double Kp(std::size_t joint) const { return kp_[joint]; }
  double Kd(std::size_t joint) const { return kd_[joint]; }
  /// Net torque of exo joint `joint` (model index) in the last physics step, N m: the PD law
  /// including its damping, within the drive's peak torque and torque-speed line.
  double DriveTorque(std::size_t joint) const { return drive_torque_[joint]; }
  /// The wearer's own torque on exo joint `e` in the last physics step, N m (WearerMuscles).
  double WearerTorque(ExoJoint e) const { return wearer_torque_[static_cast<std::size_t>(e)]; }
  /// Sets the wearer's strength, [0, 1] (WearerMuscles::strength); next step. Throws
  /// std::invalid_argument out of range.
  void SetWearerStrength(double strength);

  /// Copies the measured state for a controller. No allocation.
  void FillState(RobotState* state) const;

  // --- state, valid after Reset and every Step ---
  double Time() const { return time_; }
  /// Reference progress in gait cycles since phase 0 of the clip (phase0 + t / T).
  double Cycles() const { return phase0_ + time_ / gait_->CycleDuration(); }
  /// Reference phase in [0, 1).
  double Phase() const { return WrapPhase(Cycles()); }
  /// Right-foot touchdowns since reset (the model's own gait cycles).
  int Touchdowns() const { return touchdowns_.Count(); }
  const GaitState& Reference() const { return reference_; }
  double JointAngle(std::size_t joint) const { return data_->qpos[qpos_adr_[joint]]; }
  double JointVelocity(std::size_t joint) const { return data_->qvel[dof_adr_[joint]]; }
  /// Exo joint angles in ExoJoint order, model convention.
  std::array<double, kExoJointCount> ExoAngles() const;
  /// Clinical flexion of the exo joints, ExoJoint order.
  std::array<double, kExoJointCount> ExoFlexion() const;
  Eigen::Vector3d PelvisPosition() const;
  Eigen::Vector3d PelvisVelocity() const;        ///< world, m/s
  Eigen::Vector3d PelvisAngularVelocity() const; ///< pelvis frame, rad/s
  Eigen::Matrix3d PelvisRotation() const;
  const BalanceState& Balance() const { return balance_.State(); }
  InteractionForceModel& Interaction() { return interaction_; }
  const InteractionForceModel& Interaction() const { return interaction_; }
  bool Fallen() const { return fallen_; }
  /// True while a push perturbation acts.
  bool PushActive() const;
  const PerturbationScheduler& Scheduler() const { return scheduler_; }
  /// Events fired by the last Step (indices into Scheduler().Events()).
  std::size_t FiredCount() const { return fired_count_; }
  std::size_t Fired(std::size_t i) const { return fired_[i]; }
  /// Ends every perturbation that lasts "until released".
  void ReleasePerturbations();
  /// Sets the floor's sliding friction (SimConfig::friction, [0.05, 3]); takes effect at the next
  /// step. Throws std::invalid_argument out of range.
  void SetFriction(double friction);
  /// Sets the training assist's strength in [0, 1] (SimConfig::assist).
  void SetAssistStrength(double strength);
  const ReferenceGait& Gait() const { return *gait_; }
  const SimConfig& Config() const { return config_; }
  const mjModel* Model() const { return model_.get(); }
  const mjData* Data() const { return data_.get(); }
  /// Total mass of the model, kg.
  double TotalMass() const { return total_mass_; }

 private:
  struct ActivePush {
    int body = -1, site = -1;
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    double until_s = 0;  // < 0: until released
    bool active = false;
  };
  void ApplyExternalForces();
  void ApplyAssist();
  void ComputeTorques(const JointTargets& targets);
  void StartFiredEvents();
  void UpdateFallAndTouchdown();

  SimConfig config_;
  std::shared_ptr<const ReferenceGait> gait_;
  MjModelPtr model_;
  MjDataPtr data_;
  BalanceEstimator balance_;
  InteractionForceModel interaction_;
  PerturbationScheduler scheduler_;
  std::array<int, kJointCount> qpos_adr_{}, dof_adr_{}, actuator_{};
  std::array<double, kJointCount> kp_{}, kd_{}, torque_limit_{}, drive_torque_{};
  std::array<double, kExoJointCount> wearer_torque_{};
  std::array<int, 5> segment_body_{}, segment_site_{};
  std::vector<bool> geom_is_foot_;
  std::array<ActivePush, PerturbationScheduler::kMaxEvents> pushes_{};
  std::array<std::size_t, PerturbationScheduler::kMaxEvents> fired_{};
  std::size_t fired_count_ = 0;
  int pelvis_body_ = -1, right_foot_body_ = -1, substeps_ = 1;
  double total_mass_ = 0, time_ = 0, phase0_ = 0;
  int floor_geom_ = -1;
  // control steps since Reset; time_ = ticks_ * control_dt (summing control_dt drifts below
  // the nominal instant, e.g. 10 x 0.02 = 0.19999999999999998, and time triggers fire late)
  long long ticks_ = 0;
  Eigen::Vector3d applied_force_ = Eigen::Vector3d::Zero();
  GaitState reference_;
  bool perturbed_tick_ = false;  ///< a push or interaction force acted during the last tick
  bool fallen_ = false;
  TouchdownCounter touchdowns_;
  uint64_t protocol_seed_ = 0;
};

}  // namespace exo
