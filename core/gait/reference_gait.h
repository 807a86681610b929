#pragma once
// The physiological reference trajectory (paper §2.1's S_c, §4.1's extreme point Y): one looping
// gait cycle of all 30 joints plus the root, interpolated by phase.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/gait/joints.h"

namespace exo {

/// One key frame of the reference, in model coordinates (core/gait/joints.h).
struct GaitFrame {
  Eigen::Vector3d root_pos = Eigen::Vector3d::Zero();  ///< pelvis position, world, m
  Eigen::Quaterniond root_quat = Eigen::Quaterniond::Identity();  ///< pelvis orientation
  std::array<double, kJointCount> q{};                            ///< joint angles, rad
};

/// Reference state at one phase.
struct GaitState {
  std::array<double, kJointCount> q{};   ///< joint angles, rad
  std::array<double, kJointCount> qd{};  ///< joint velocities, rad/s
  Eigen::Vector3d root_pos = Eigen::Vector3d::Zero();  ///< within the cycle (x from 0)
  Eigen::Quaterniond root_quat = Eigen::Quaterniond::Identity();
  Eigen::Vector3d root_vel = Eigen::Vector3d::Zero();  ///< m/s, world
  Eigen::Vector3d root_angvel = Eigen::Vector3d::Zero();  ///< rad/s, world
};

/// Result of NearestPoint: the phase and the four sagittal exo joints' angles and velocities
/// there.
struct NearestGaitPoint {
  double phase = 0;
  std::array<double, kExoJointCount> q{};   ///< ExoJoint order, rad
  std::array<double, kExoJointCount> qd{};  ///< ExoJoint order, rad/s
  double distance = 0;                      ///< L2 distance, rad
};

/// A looping gait cycle. Immutable after construction; every method is const and may be called
/// from any thread, including the control tick (no allocation after construction).
class ReferenceGait {
 public:
  /// `frames` are equally spaced key frames of one cycle; the last frame closes the loop (its
  /// joint angles equal the first's, its root is advanced by one stride). Throws
  /// std::invalid_argument if fewer than 4 frames or a non-positive duration.
  ReferenceGait(std::vector<GaitFrame> frames, double cycle_duration_s);

  /// Loads the DeepMimic walking clip (resources/gait/humanoid3d_walk.txt) and converts it to
  /// the model's joints. Throws std::runtime_error naming the file and the problem.
  static ReferenceGait LoadDeepMimic(const std::string& path);

  /// Duration of one gait cycle, s.
  double CycleDuration() const { return cycle_duration_s_; }
  /// Forward advance of the root over one cycle, m.
  double StrideLength() const { return stride_; }
  /// Mean walking speed of the clip, m/s.
  double Speed() const { return stride_ / cycle_duration_s_; }

  /// State at `phase` (any real; wrapped into [0, 1)). Periodic Catmull-Rom interpolation of
  /// the key frames: positions and velocities are continuous across frames and the loop.
  GaitState At(double phase) const;
  /// Pelvis orientation at `phase` with a continuous angular velocity: Catmull-Rom of the key
  /// frames' rotation vectors. At() keeps DeepMimic's convention, a slerp per key-frame interval
  /// whose angular velocity is constant within it and jumps at key frames (up to 0.8 rad/s
  /// here); the policies were trained on its reset states. Angular momentum needs this one
  /// (core/sim/reference_dynamics.h): the jumps are impulses.
  Eigen::Quaterniond SmoothRootRotation(double phase) const;
  /// Joint angles only (cheaper than At), rad.
  void JointAngles(double phase, double* q) const;

  /// §4.1's extreme point: the point of the reference closest (L2 over the four sagittal exo
  /// joints, ExoJoint order) to `exo_q`, searched on a 400-point table of the cycle.
  NearestGaitPoint NearestPoint(const std::array<double, kExoJointCount>& exo_q) const;

  /// Key frames (the last closes the loop).
  const std::vector<GaitFrame>& Frames() const { return frames_; }

 private:
  // root position of key frame i of the unrolled loop (i may be < 0 or > frames - 1)
  Eigen::Vector3d RootAt(int i) const;

  std::vector<GaitFrame> frames_;
  double cycle_duration_s_;
  double stride_;
  std::vector<NearestGaitPoint> nearest_table_;  // NearestPoint's table (distance unused)
};

/// Wraps a phase into [0, 1).
double WrapPhase(double phase);

}  // namespace exo
