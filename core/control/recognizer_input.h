#pragma once
// What the abnormal command recognizer and corrector see (paper §3.1, §3.2, §4.1): the
// balance-related state M_B, the compliance-related state M_S, the BDMG's command X and the
// reference's extreme point Y, and the feature vectors built from them. Versioned like the
// BDMG's observation: a supervised model file records kRecognizerSpecVersion and refuses to
// load against another.
//
// RecognizerInput (raw values, SI units):
//   M_B  zmp            cart-table ZMP − pelvis, heading frame (yaw removed), x, y, m; ±1 m clip
//        support_centre support-polygon centroid − pelvis, heading frame, m (0, 0 if airborne)
//        xcom           XCoM − pelvis, heading frame, m; ±1 m clip                         (v2)
//        xcom_margin    signed distance of the XCoM to the polygon edge (+ inside), m, clipped
//                       to ±1 m (−1 if airborne)                                           (v2)
//        balanced       b_t, the balance flag now (1, 0)                                    (v2)
//        hull_points    number of vertices of the support polygon's convex hull
//        q              all 30 joint angles, rad (model order, core/gait/joints.h)
//        Decision (v2; docs/decisions/balance-flag.md): b is one-step capturability of the XCoM
//        (core/control/balance_flag.h), which depends on the CoM's velocity, and it is
//        debounced, so b_{t+1} depends on b_t. The paper's M_B (ZMP, centre, hull points, joint
//        angles) holds neither, so v1's balance network could not see what its label is made
//        of (94.1 % held-out, 96 % wanted). The XCoM, its margin and b_t are added.
//   M_S  force          interaction force (F_x, F_y, F_z) in the loaded segment's joint frame, N
//        force_leg      the force-bearing segment (ForceLeg; kNone when no force acts)
//        segment_centre thigh and shank strap centres of both legs in their joint frames, (x, z),
//                       m, ForceLeg order (right thigh, left thigh, right shank, left shank).
//                       Decision: from the joint angles, x = −r sin θ, z = −r cos θ (r = 0.24 m
//                       thigh about hip_y, 0.19 m shank about knee_y; sagittal, as §5.2's force
//                       model and the admittance controller), so that every backend (MuJoCo or
//                       the CAN bus) yields the same inputs without further sensors.
//        exo_qd         hip and knee sagittal joint velocities, ExoJoint order, rad/s      (v3)
//   X    command        the BDMG's hip and knee sagittal position commands, ExoJoint order, rad
//   Y    nearest        §4.1's extreme point: ReferenceGait::NearestPoint of the measured exo
//                       joint angles (L2 over the four), ExoJoint order, rad
//   (not a feature)     f_max of the loaded segment, N (RobotState::force_f_max)
//
// Feature vectors of spec v3 (floats, in this order):
//   balance    (43) = zmp 2, support_centre 2, xcom 2, xcom_margin 1, balanced 1, hull_points 1,
//                     q 30 | X 4                                            (as in v2)
//   compliance (25) = force 3, force_leg one-hot 4 (all 0 for kNone), segment_centre 8 |
//                     (v3) |F| 1, exo_qd 4, StrapForceAhead(kStrapForceAheadS) 1 | X 4
//   corrector  (62) = balance M_B 39 | compliance M_S 15 | X 4 | Y 4       (as in v2)
// Decision (v3; docs/decisions/recognizer-persistence.md): the v2 compliance network lost to
// persistence (next label = this label) on held-out data; its loss was the cause
// (core/learn/recognizer_training.h). It also saw the force and the segments' positions but not
// how they move. v3 adds the motion: the joint velocities, |F| itself, and §5.2's strap law
// carried one control step ahead at them; they make the predicted force better, not the flags. The balance and corrector vectors did not change, so their v2 files
// still load (kBalanceSpecSince, kCorrectorSpecSince); a v2 compliance file is refused.
// X is last in the balance and compliance vectors (kBalanceCommandOffset,
// kComplianceCommandOffset): the PSO rewrites only those four rows per particle.
//
// Compliance decision (the paper's Table 5 says cross-entropy with one output; §3.2 says the
// label is "the scalar value of the interaction force at the next time step"): the compliance
// network regresses f_{t+1} = |F| at the next step, in N. The abnormal class is
// f_{t+1} >= ComplianceToleranceN(segment) = min(f_max of the segment, 180 N safety threshold),
// i.e. from 180 N on a thigh, from 65 N on a shank (AtOrAboveTolerance); with no force nothing
// is abnormal. "At or above": the strap force saturates at f_max (core/sim/interaction_force.h),
// so a shank pushed to its limit reads exactly 65 N, and "above" made that label a coin toss of
// rounding (2 685 of 3 022 shank samples sat at 65.00 N). A predicted force flags from 95 % of
// the tolerance of the segment loaded now (PredictedOverload); accuracy, precision and recall
// of the abnormal class compare those flags with the labels.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/control/robot_state.h"
#include "core/metrics/clinical_limits.h"
#include "core/gait/reference_gait.h"

namespace exo {

/// Version of the recognizer / corrector input layout. Bump on any change of the features.
inline constexpr uint32_t kRecognizerSpecVersion = 3;
/// The first spec version with this code's vector of each network: files from it on load.
inline constexpr uint32_t kBalanceSpecSince = 2;
inline constexpr uint32_t kComplianceSpecSince = 3;
inline constexpr uint32_t kCorrectorSpecSince = 2;
inline constexpr int kBalanceStateSize = 39;     ///< M_B
inline constexpr int kComplianceStateSize = 15;  ///< M_S
inline constexpr int kComplianceMotionSize = 6;  ///< (v3) |F|, exo_qd, StrapForceAhead
inline constexpr int kBalanceFeatureCount = kBalanceStateSize + 4;
inline constexpr int kComplianceFeatureCount = kComplianceStateSize + kComplianceMotionSize + 4;
inline constexpr int kCorrectorFeatureCount = kBalanceStateSize + kComplianceStateSize + 8;
/// Index of X's first entry in the balance / compliance feature vectors.
inline constexpr int kBalanceCommandOffset = kBalanceStateSize;
inline constexpr int kComplianceCommandOffset = kComplianceStateSize + kComplianceMotionSize;
/// Horizon of the v3 strap-force feature, s: one 50 Hz control step (SimConfig::control_dt),
/// the recognizer's "next time step" (§3.2). Part of the spec: a file's features were made with it.
inline constexpr double kStrapForceAheadS = 0.02;

/// Strap centre radii of §5.2 / DESIGN.md "Interaction force", m.
inline constexpr double kThighCentreRadiusM = 0.24;
inline constexpr double kShankCentreRadiusM = 0.19;
/// Strap stiffness k of §5.2 / DESIGN.md "Interaction force", N/m.
inline constexpr double kStrapStiffnessNPerM = 4000;

/// What the cuffs feel of the wearer's own hip and knee torque (WearerMuscles,
/// core/sim/exo_simulation.h), N: the torque of each shared joint over its strap's lever (thigh
/// strap for the hip, shank strap for the knee), the largest of the four. `torque_nm` in
/// ExoJoint order. No allocation.
inline double WearerCuffForceN(const std::array<double, kExoJointCount>& torque_nm) noexcept {
  double f = 0;
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    const bool hip = e == static_cast<std::size_t>(ExoJoint::kRightHip) ||
                     e == static_cast<std::size_t>(ExoJoint::kLeftHip);
    f = std::max(f, std::abs(torque_nm[e]) / (hip ? kThighCentreRadiusM : kShankCentreRadiusM));
  }
  return f;
}

/// M_B, M_S, X, Y of one tick (see the file comment). Plain fixed-size value type.
struct RecognizerInput {
  // M_B
  std::array<double, 2> zmp{};
  std::array<double, 2> support_centre{};
  std::array<double, 2> xcom{};
  double xcom_margin = 0;
  bool balanced = false;  ///< b_t
  int hull_points = 0;
  std::array<double, kJointCount> q{};
  // M_S
  std::array<double, 3> force{};
  ForceLeg force_leg = ForceLeg::kNone;
  std::array<double, 8> segment_centre{};  ///< (x, z) × ForceLeg order
  std::array<double, kExoJointCount> exo_qd{};  ///< (v3) exo joint velocities, ExoJoint order, rad/s
  // X and Y
  std::array<double, kExoJointCount> command{};
  std::array<double, kExoJointCount> nearest{};
  std::array<double, kExoJointCount> nearest_qd{};  ///< Y's reference velocities (not a feature), rad/s
  double force_f_max = kFMaxHipN;  ///< f_max of the loaded segment (not a feature), N
};

/// Fills `out` from a measured state, the BDMG's exo command `command` (ExoJoint order, rad)
/// and the reference (for Y). Any thread; never allocates, never throws.
void FillRecognizerInput(const RobotState& state, const std::array<double, kExoJointCount>& command,
                         const ReferenceGait& gait, RecognizerInput* out) noexcept;

/// Strap centres (x, z) of the four segments from the joint angles (file comment), ForceLeg order.
std::array<double, 8> SegmentCentresFromAngles(const std::array<double, kJointCount>& q) noexcept;

/// §5.2's strap force, N, if the loaded segment's joint stood at its entry of `command`
/// (ExoJoint order, rad; a thigh moves with its hip, a shank with its knee): the wearer's aim
/// is recovered from the measured force as p_aim = p + F / k (a lower bound of its distance
/// while |F| is saturated at f_max), and the result is k |p_aim − p(command)|. 0 with no force.
/// At the measured joint angle it is |F|. Any thread; never allocates, never throws.
double StrapForceAtCommand(const RecognizerInput& in, const double* command) noexcept;

/// §5.2's strap force, N, `dt_s` ahead if the loaded joint kept its measured velocity: the
/// force moves by −k times the segment centre's displacement, ends (0) when the centre passes
/// the wearer's aim (F_x changes sign) or drops below f_min, and saturates at the segment's
/// f_max. A saturated force hides how far the aim lies, so it is then a lower bound. 0 with no
/// force. Any thread; never allocates, never throws.
double StrapForceAhead(const RecognizerInput& in, double dt_s) noexcept;

/// Writes the spec-v3 feature vectors (kBalanceFeatureCount / kComplianceFeatureCount /
/// kCorrectorFeatureCount floats). Never allocate.
void BalanceFeatures(const RecognizerInput& in, float* out) noexcept;
void ComplianceFeatures(const RecognizerInput& in, float* out) noexcept;
void CorrectorFeatures(const RecognizerInput& in, float* out) noexcept;

/// f_max of a segment (§2.2): 300 N thighs (hip), 65 N shanks (knee), 300 N for kNone.
constexpr double SegmentFMaxN(ForceLeg leg) noexcept {
  return (leg == ForceLeg::kRightShank || leg == ForceLeg::kLeftShank) ? kFMaxKneeN : kFMaxHipN;
}
/// Largest next-step force that is not abnormal: min(f_max, 180 N); +infinity for kNone.
constexpr double ComplianceToleranceN(ForceLeg leg) noexcept {
  if (leg == ForceLeg::kNone) return std::numeric_limits<double>::infinity();
  return SegmentFMaxN(leg) < kForceSafetyThresholdN ? SegmentFMaxN(leg) : kForceSafetyThresholdN;
}
/// Force resolution of the abnormal-force test, N (a force sensor's, far below any tolerance).
inline constexpr double kForceResolutionN = 0.01;
/// The abnormal compliance condition: `force_n` at or above the tolerance of `leg`.
constexpr bool AtOrAboveTolerance(double force_n, ForceLeg leg) noexcept {
  return force_n >= ComplianceToleranceN(leg) - kForceResolutionN;
}
/// The recognizer's compliance flag on a predicted next-step force: from 95 % of the tolerance.
/// The margin is a decision: the labels pile up at the saturated limit itself (a shank at
/// exactly 65 N), where a regression lands half of its predictions just below; a recognizer
/// that must act before the limit flags a little early.
inline constexpr double kPredictedOverloadShare = 0.95;
constexpr bool PredictedOverload(double predicted_force_n, ForceLeg leg) noexcept {
  return predicted_force_n >= kPredictedOverloadShare * ComplianceToleranceN(leg);
}
/// §2.2's compliance reward r_s of a force `force_n` on a segment with `f_max`:
/// 1 below f_min (10 N), else ((f_max − f)/f_max)^3, floored at 0.
double ComplianceReward(double force_n, double f_max) noexcept;

}  // namespace exo
