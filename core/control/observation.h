#pragma once
// Observation and action spec of the BDMG (paper §2.1), versioned: a model file records the
// spec version it was trained with and refuses to load against another.
//
// Decision: the paper's 78 inputs cannot hold what §2.1 lists (30 q̂ + 30 q + 30 q̇ alone are
// 90). Spec v1 keeps every listed quantity and adds what a floating base needs to balance
// (orientation, phase); pelvis x, y are left out (walking is translation invariant), ZMP and
// support centre are relative to the pelvis in the heading frame (yaw removed).
//
// Observation (116 floats in v4; v3 had the first 114, v1 and v2 the first 112):
//   [0, 30)    q̂: reference joint angles at the current phase, rad        (S_c)
//   [30, 60)   q: joint angles, rad
//   [60, 90)   q̇ × 0.1: joint velocities, rad/s scaled
//   [90]       pelvis height, m                                            (p_b)
//   [91, 94)   pelvis linear velocity, heading frame, m/s                  (ṗ_b)
//   [94, 97)   pelvis angular velocity, pelvis frame, rad/s (gyro)         (ω_b)
//   [97, 100)  world up vector in the pelvis frame (orientation)
//   [100, 102) ZMP - pelvis, heading frame x, y, m                         (p_m)
//   [102, 104) support-polygon centre - pelvis, heading frame, m          (p_u)
//   [104]      ZMP inside the support polygon, debounced (1, 0). The paper's b; b itself is
//              now capturability (core/control/balance_flag.h). The element keeps its
//              meaning so that spec-v3 policies run unchanged                (b)
//   [105]      f_x / 100 N                                                 (f_x)
//   [106, 110) force-bearing segment one-hot (right thigh, left thigh, right shank, left shank)
//   [110, 112) sin, cos of 2π·phase
//   [112, 114) sin, cos of the pelvis heading ψ (yaw about world z; the walk goes along +x) (v3)
//   [114, 116) strap force F_x, F_z of the loaded segment in its joint's frame (x forward,
//              z up; RobotState::force_local) / 100 N, 0 without an interaction          (v4)
//
// Action (60 floats, clipped to [-1, 1]): residuals around the reference (§2.1's target
// positions and velocities of the 30 joints):
//   target q_i  = q̂_i  + 0.4 rad   × a_i        (i < 30)
//   target q̇_i = q̂̇_i + 0.5 rad/s × a_{30+i}
// The untrained policy (a = 0) is therefore whole-body position control of the reference.
//
// Versions: v1 had 2 rad/s per unit of velocity residual; with kd = 100 N m s/rad that is
// 200 N m per unit, so exploration noise alone (σ ≈ 0.37) shook every joint with ±74 N m.
// v2 (observation unchanged) takes 0.5 rad/s: the velocity residual now corrects damping
// rather than dominating the PD law.
// v3 appends the heading. Everything else is in the heading frame, so a v2 policy could not see
// its yaw: walking without the training assist's pelvis torque, it drifted into circles (yaw
// 2.7 rad after 18 s, 0.39 m/s forward). Because v3 only appends, `train --init` widens a v2
// checkpoint (TrpoTrainer::InitializeFromCheckpoint): it acts as before and learns the new
// inputs. v2 model files are refused by the spec check.
// v4 appends the signed strap force. Decision (the paper's S_r has the scalar f_x only): with
// |F| and the segment alone a policy cannot tell a push forward from a push back, so it cannot
// learn which way to yield (docs/decisions/observation-spec.md). F / k is the offset to the
// wearer's aim.
// v3 model files still load: they are widened (PolicyModel::WithExtraObservations, zero
// weights on the new inputs) and act exactly as before.

#include <cstddef>
#include <cstdint>

#include "core/control/robot_state.h"
#include "core/gait/reference_gait.h"

namespace exo {

inline constexpr uint32_t kObservationSpecVersion = 4;
inline constexpr std::size_t kObservationSize = 116;
/// Oldest spec whose observation is a prefix of this one (PolicyModel::Expectations).
inline constexpr uint32_t kObservationPrefixSinceSpec = 3;
inline constexpr std::size_t kActionSize = 60;
inline constexpr double kActionPositionScale = 0.4;  ///< rad per unit action
inline constexpr double kActionVelocityScale = 0.5;  ///< rad/s per unit action

/// Writes the observation into `out` (kObservationSize floats); `reference` is the
/// reference at the state's phase, `phase` in [0, 1). No allocation; any thread.
void BuildObservation(const RobotState& state, const GaitState& reference, double phase, float* out);
/// Turns an action (kActionSize floats) into PD targets around `reference`.
/// Non-finite entries count as 0. No allocation.
void ActionToTargets(const GaitState& reference, const float* action, JointTargets* targets);
/// Targets equal to the reference (position control of all 30 joints).
void ReferenceTargets(const GaitState& reference, JointTargets* targets);
/// The four exoskeleton joints' targets equal to the reference (the paper's position control);
/// the wearer's 26 are left as they are. No allocation.
void ExoReferenceTargets(const GaitState& reference, JointTargets* targets);

}  // namespace exo
