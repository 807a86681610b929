#pragma once
// The 30 joint degrees of freedom of the human-exoskeleton model (paper Table 9) and the
// project's sign convention, fixed here once (DESIGN.md "Units").
//
// Frames: world and every body are z-up, x forward (walking direction), y to the left.
// Every joint angle is a right-handed rotation about its body axis, in rad. Hence, sagittal:
//   hip_y   > 0 : thigh swings backward  (extension);  clinical hip flexion  = -hip_y
//   knee_y  > 0 : shank swings backward  (flexion);    clinical knee flexion = +knee_y
//   ankle_y > 0 : toes go down (plantarflexion);       clinical dorsiflexion = -ankle_y
// Spherical joints are three hinges x, y, z in that order (R = Rx(a) Ry(b) Rz(c)).
// UI and exports that show clinical flexion angles convert with ClinicalFlexion().

#include <array>
#include <cstddef>
#include <string_view>

namespace exo {

/// Number of joint DoF besides the floating root.
inline constexpr std::size_t kJointCount = 30;

/// Joint names in model (qpos) order; the MJCF names its joints exactly so.
inline constexpr std::array<std::string_view, kJointCount> kJointNames = {
    "chest_x",          "chest_y",          "chest_z",          "neck_x",
    "neck_y",           "neck_z",           "right_shoulder_x", "right_shoulder_y",
    "right_shoulder_z", "right_elbow_y",    "right_wrist_y",    "left_shoulder_x",
    "left_shoulder_y",  "left_shoulder_z",  "left_elbow_y",     "left_wrist_y",
    "right_hip_x",      "right_hip_y",      "right_hip_z",      "right_knee_y",
    "right_ankle_x",    "right_ankle_y",    "right_ankle_z",    "left_hip_x",
    "left_hip_y",       "left_hip_z",       "left_knee_y",      "left_ankle_x",
    "left_ankle_y",     "left_ankle_z"};

/// The four motorised exoskeleton joints, in the order used by every per-joint figure and
/// JSON key (tracking_error_rad: right_hip, left_hip, right_knee, left_knee).
enum class ExoJoint { kRightHip = 0, kLeftHip = 1, kRightKnee = 2, kLeftKnee = 3 };
inline constexpr std::size_t kExoJointCount = 4;
/// Index into the 30 joints of each ExoJoint.
inline constexpr std::array<std::size_t, kExoJointCount> kExoJointIndex = {17, 24, 19, 26};
/// JSON / report key of each ExoJoint.
inline constexpr std::array<std::string_view, kExoJointCount> kExoJointKeys = {
    "right_hip", "left_hip", "right_knee", "left_knee"};

/// True when joint i (0..29) is one of the exoskeleton's motors.
constexpr bool IsExoJoint(std::size_t i) {
  for (std::size_t e : kExoJointIndex) {
    if (e == i) return true;
  }
  return false;
}

/// Clinical flexion angle (rad, flexion positive) of an exoskeleton joint from its model angle.
constexpr double ClinicalFlexion(ExoJoint j, double model_angle) {
  return (j == ExoJoint::kRightHip || j == ExoJoint::kLeftHip) ? -model_angle : model_angle;
}

}  // namespace exo
