#pragma once
// The paper's comparison controller [29], admittance control (§6.2): "admittance control was
// applied only to the joints of the load-bearing leg. Position control was used for the other
// joints". The load-bearing leg is the leg whose thigh or shank carries the interaction force
// (RobotState::force_leg).
//
// Per exo joint j a virtual mass-spring-damper driven by the interaction torque,
//
//   M θ̈_a + B θ̇_a + K θ_a = τ_int,j          target q_j = q̂_j + θ_a,  q̇_j = q̂̇_j + θ̇_a,
//
// where q̂ is position control's trajectory (the learned gait, or the clip), so the reference yields to the wearer by τ/K in steady state and returns to it when the force
// is gone.
//
// Interaction torque (the strap force F = RobotState::force_local, in the loaded segment's
// parent-joint frame: x forward, z up, sagittal; core/sim/interaction_force.h). The force acts at
// the segment centre p = (−r sin θ, −r cos θ) of the joint angle θ (model convention: θ about +y,
// core/gait/joints.h), and its torque about +y is τ = p_z F_x − p_x F_z:
//   thigh force (r = 0.24 m): hip  τ = −r_t cos θ_hip F_x + r_t sin θ_hip F_z;  knee τ = 0.
//   shank force (r = 0.19 m): knee τ = −r_s cos θ_knee F_x + r_s sin θ_knee F_z;
//                             hip  τ = τ_knee − L_thigh F_x (the shank centre seen from the hip,
//                             the thigh taken straight down its own axis, L_thigh = 0.42 m as in
//                             the MJCF; the frame rotation between thigh and pelvis is about y
//                             and leaves the y torque unchanged).
// Hip abduction/rotation are ignored (sagittal model, as the force model itself).
//
// Parameters (AdmittanceParams defaults), chosen for the simulator's PD drives (kp 1000 N m/rad)
// and the §5.2 strap (k = 4000 N/m, i.e. k r² ≈ 230 N m/rad at the thigh, 144 at the shank):
//   M = 1 kg m²:       virtual inertia; with K it puts the free natural frequency at
//                      √(K/M) ≈ 7 rad/s (1.1 Hz), slower than the 50 Hz control rate by far
//                      (ω dt = 0.14) and faster than a gait phase (~1 s cycle).
//   B = 20 N m s/rad:  ζ = B / (2√(KM)) ≈ 1.4 alone — no overshoot back through the reference
//                      once the force ends (return time constant ≈ 0.35 s); loaded by the strap
//                      (K + k r² ≈ 280 N m/rad) ζ ≈ 0.6, so the offset reaches the wearer within
//                      ~0.3-0.5 s: the "visible within ~0.5 s" response of Figure 14.
//   K = 50 N m/rad:    static compliance: 30 N at the thigh (7 N m) moves the reference by
//                      0.14 rad; the strap force then settles at K / (K + k r²) ≈ 18 % of its
//                      initial value (40 N → ~7 N, below the 10 N f_min).
//   max offset 0.5 rad: |θ_a| is clamped (and θ̇_a zeroed at the stop), a guard against large
//                      forces pushing the target out of the physiological range.
// Integration: velocity-implicit (backward) Euler on the linear spring-damper each control
// period dt: θ̇' = (θ̇ + dt (τ − K θ)/M) / (1 + dt B/M + dt² K/M), θ' = θ + dt θ̇'. Unconditionally
// stable, and its fixed point is exactly θ = τ/K.
//
// Every exo joint integrates every tick; joints of the unloaded leg have τ = 0, so with no force
// ever their offset stays 0 and the command equals position control; when the load ends or moves
// to the other leg, the previous leg's offset decays back to the reference with the model's own
// dynamics instead of jumping.

#include <array>

#include "core/control/controller.h"

namespace exo {

/// Parameters of the virtual mass-spring-damper, per joint (identical for hips and knees).
struct AdmittanceParams {
  double mass = 1.0;          ///< M, kg m²
  double damping = 20.0;      ///< B, N m s/rad
  double stiffness = 50.0;    ///< K, N m/rad
  double max_offset_rad = 0.5;  ///< |θ_a| limit, rad
  double thigh_radius_m = 0.24;   ///< hip to thigh-strap centre (§5.2)
  double shank_radius_m = 0.19;   ///< knee to shank-strap centre (§5.2)
  double thigh_length_m = 0.42;   ///< hip to knee (MJCF: 0.4215 m)

  /// Throws std::invalid_argument naming the field when a value is not finite and positive.
  void Validate() const;
};

/// Interaction torque about +y at each exo joint (ExoJoint order), N m, from the state's force
/// (see the file comment). Zero when no force acts. Any thread; no allocation.
std::array<double, kExoJointCount> InteractionTorques(const RobotState& state,
                                                      const AdmittanceParams& params) noexcept;

/// Admittance on the load-bearing leg's hip and knee, position control elsewhere (§6.2).
/// Control thread: Compute never allocates or throws; a non-finite torque or state returns
/// kHold and leaves the state unchanged.
class AdmittanceController final : public Controller {
 public:
  /// `trajectory`: what the position-controlled joints follow and the admittance offsets are
  /// added to (the learned gait, as PositionController); null: the reference clip. Throws
  /// std::invalid_argument (AdmittanceParams::Validate).
  explicit AdmittanceController(AdmittanceParams params = {},
                                std::shared_ptr<const ExoTrajectory> trajectory = nullptr);
  std::string_view Name() const override { return "admittance"; }
  /// Clears the virtual offsets and velocities.
  void Reset() override;
  ControlStatus Compute(const ControlInput& in, JointTargets* targets,
                        uint32_t* flags) noexcept override;

  const AdmittanceParams& Params() const { return params_; }
  /// Current offsets θ_a (rad) and velocities θ̇_a (rad/s), ExoJoint order.
  const std::array<double, kExoJointCount>& Offset() const { return offset_; }
  const std::array<double, kExoJointCount>& OffsetVelocity() const { return velocity_; }

 private:
  AdmittanceParams params_;
  std::shared_ptr<const ExoTrajectory> trajectory_;
  std::array<double, kExoJointCount> offset_{};
  std::array<double, kExoJointCount> velocity_{};
};

}  // namespace exo
