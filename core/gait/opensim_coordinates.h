#pragma once
// The exoskeleton's joints as OpenSim coordinates, for `.mot` exports (OpenSim's gait2392 model,
// whose coordinate names Rajagopal 2015 shares): hip_flexion_r/l is positive in flexion,
// knee_angle_r/l is negative in flexion (gait2392's range -120..10 deg). The conversion from the
// model angle (core/gait/joints.h: hip_y > 0 extension, knee_y > 0 flexion) is written here once.
// Rajagopal 2015 counts knee_angle positive in flexion: a .mot for it negates the knee columns.

#include <array>
#include <string_view>

#include "core/gait/joints.h"

namespace exo {

/// OpenSim coordinate name of each ExoJoint, in ExoJoint order.
inline constexpr std::array<std::string_view, kExoJointCount> kOpenSimCoordinates = {
    "hip_flexion_r", "hip_flexion_l", "knee_angle_r", "knee_angle_l"};

/// gait2392's coordinate value (rad) of an exoskeleton joint from its model angle: hip flexion
/// = clinical flexion = -hip_y; knee_angle = -(clinical knee flexion) = -knee_y.
constexpr double OpenSimCoordinate(ExoJoint j, double model_angle) {
  const bool hip = j == ExoJoint::kRightHip || j == ExoJoint::kLeftHip;
  return hip ? ClinicalFlexion(j, model_angle) : -ClinicalFlexion(j, model_angle);
}

}  // namespace exo
