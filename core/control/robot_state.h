#pragma once
// What a controller sees of the human-exoskeleton system at one tick, whichever backend
// (MuJoCo or the CAN bus) measured it. Plain, fixed-size value type: filled without allocating.

#include <array>

#include <Eigen/Core>

#include "core/geometry/convex_polygon.h"
#include "core/gait/joints.h"
#include "core/metrics/clinical_limits.h"
#include "core/metrics/sample.h"

namespace exo {

/// Measured state. World frame z-up, SI units, joint angles in the model convention.
struct RobotState {
  double time_s = 0;                               ///< backend time since session start
  std::array<double, kJointCount> q{};             ///< joint angles, rad (hardware: exo joints
                                                   ///< measured, others estimated)
  std::array<double, kJointCount> qd{};            ///< joint velocities, rad/s
  Eigen::Vector3d pelvis_pos = Eigen::Vector3d::Zero();    ///< m
  Eigen::Vector3d pelvis_vel = Eigen::Vector3d::Zero();    ///< m/s, world
  Eigen::Vector3d pelvis_gyro = Eigen::Vector3d::Zero();   ///< rad/s, pelvis frame
  Eigen::Matrix3d pelvis_rot = Eigen::Matrix3d::Identity();  ///< pelvis to world
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();   ///< cart-table ZMP
  Eigen::Vector2d cop = Eigen::Vector2d::Zero();   ///< centre of pressure of the sole cells
                                                   ///< (insoles; the model's sole cells)
  Eigen::Vector2d xcom = Eigen::Vector2d::Zero();  ///< extrapolated CoM c + ċ/ω0 (Hof 2005)
  ConvexPolygon support;                           ///< support polygon
  Eigen::Vector2d support_centre = Eigen::Vector2d::Zero();
  double zmp_support_scale = 0;                    ///< cart-table ZMP in `support`, see
                                                   ///< ConvexPolygon::SupportScale
  double cop_support_scale = 0;  ///< Table 11: the CoP in the loaded soles' domain
                                 ///< (core/geometry/sole_support.h), <= k/100 inside k %
  double zmp_margin_m = 0;                         ///< + inside
  double xcom_margin_m = 0;                        ///< + inside
  bool zmp_inside = false;                         ///< ZMP inside the polygon (debounced)
  bool balanced = false;                           ///< b: capturable in one step (debounced,
                                                   ///< core/control/balance_flag.h)
  Eigen::Vector3d force_local = Eigen::Vector3d::Zero();  ///< interaction force, joint frame, N
  double force_n = 0;                              ///< |F|, the paper's f_x
  double force_f_max = kFMaxHipN;                       ///< f_max of the loaded segment, N
  ForceLeg force_leg = ForceLeg::kNone;
  bool perturbed = false;                          ///< a push or interaction force acted in the last tick
  bool fallen = false;                             ///< DESIGN.md "Fall"
  int touchdowns = 0;                              ///< right-foot touchdowns since start
  /// The wearer's own torque on the shared joints in the last physics step (ExoJoint order),
  /// N m, about +y; 0 on hardware, where it is not measured apart from the drives' load
  std::array<double, kExoJointCount> wearer_torque_nm{};
};

/// PD targets for the 30 joints (model order, core/gait/joints.h): rad and rad/s, and the
/// wearer's own aim on the four shared joints.
struct JointTargets {
  std::array<double, kJointCount> q{};
  std::array<double, kJointCount> qd{};
  /// Where the wearer's own hip and knee torque pulls the shared joints (ExoJoint order, rad
  /// and rad/s): the wearer model's targets for them, kept before a controller overrides the
  /// exo joints (KeepWearerAim). Without an aim the wearer adds no torque (passive).
  std::array<double, kExoJointCount> wearer_q{};
  std::array<double, kExoJointCount> wearer_qd{};
  bool has_wearer_aim = false;
};

/// Copies the exo joints' targets, as the wearer model wrote them, into the wearer's aim. Call
/// between the wearer model and the controller. No allocation.
inline void KeepWearerAim(JointTargets* t) noexcept {
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    t->wearer_q[e] = t->q[kExoJointIndex[e]];
    t->wearer_qd[e] = t->qd[kExoJointIndex[e]];
  }
  t->has_wearer_aim = true;
}

}  // namespace exo
