#pragma once
// Human-exoskeleton interaction force of paper §5.2 (DESIGN.md "Interaction force").

#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "core/control/recognizer_input.h"
#include "core/metrics/sample.h"

namespace exo {

/// Why the last interaction ended.
enum class InteractionEnd : uint8_t { kNone, kBelowFMin, kAimReached, kTimeout, kStopped };

/// Event-log text for an InteractionEnd.
constexpr const char* InteractionEndText(InteractionEnd why) {
  switch (why) {
    case InteractionEnd::kBelowFMin: return "interaction force below f_min";
    case InteractionEnd::kAimReached: return "interaction ended: the leg reached the wearer's aim";
    case InteractionEnd::kTimeout: return "interaction ended: timed out";
    case InteractionEnd::kStopped: return "interaction released";
    case InteractionEnd::kNone: break;
  }
  return "interaction ended";
}

/// Parameters of the strap model. Defaults are the paper's (§2.2, §5.2).
struct InteractionForceConfig {
  double stiffness = kStrapStiffnessNPerM;  ///< strap stiffness k, N/m
  double f_max_hip = kFMaxHipN;    ///< f_max of the thigh (hip joint), N
  double f_max_knee = kFMaxKneeN;  ///< f_max of the shank (knee joint), N
  double f_min = kFMinN;           ///< f_min: below it the wearer is satisfied, N
  double timeout_s = 3.0;      ///< an interaction ends at the latest after this time, s
};

/// The wearer's intended position of one loaded segment centre and the resulting strap force.
/// Geometry: the segment centre (site `<side>_thigh_centre` 0.24 m below the hip, or
/// `<side>_shank_centre` 0.19 m below the knee) is expressed in the frame of the segment's
/// parent body at the joint anchor (pelvis for the thigh, thigh for the shank): x forward, z up,
/// sagittal (y ignored). Initialisation (§5.2): F_r is clipped to [F_xmin, F_xmax] from the arc
/// extremes (thigh: hip angle in [-1.57, 1] rad, shank: knee angle in [0, 1.57] rad, in this
/// project's convention), x_aim = x + F_x / k, z_aim = -sqrt(r^2 - x_aim^2); afterwards
/// F = k (p_aim - p). Decision (the paper is silent): the interaction ends when |F| < f_min, when
/// the segment centre has reached or passed the aim along x (the wearer got where they wanted;
/// docs/decisions/interaction-force.md), or after timeout_s. Decision (the paper is silent): |F|
/// saturates at the segment's f_max. The strap law alone lets the force grow with the gait,
/// since the aim stays fixed in the parent frame while the walk moves the segment: a shank
/// started at 65 N reached 500 N within 0.1 s (k = 4000 N/m times a 0.12 m swing), 8x the knee's
/// f_max. The wearer's push is bounded by
/// what the paper takes as the joint's interaction-force limit (300 N hip, 65 N knee); r_s is 0
/// there. One instance per simulation; no allocation.
class InteractionForceModel {
 public:
  InteractionForceModel(const mjModel* m, InteractionForceConfig config = {});

  /// Starts an interaction on `leg` with the random initial force F_r (N, signed along the
  /// local x axis: + pushes the segment centre forward). Returns the clipped F_x.
  double Start(const mjData* d, ForceLeg leg, double f_r);
  /// Per physics step (ExoSimulation): recomputes F from the current segment position and ends
  /// the interaction when the segment reaches or passes the aim, when |F| < f_min, or on
  /// timeout. `dt` in s.
  void Update(const mjData* d, double dt);
  /// Ends the interaction now (episode reset, operator release).
  void Stop() { End(InteractionEnd::kStopped); }
  /// Interactions ended since construction, and why the last one did (event log; any thread
  /// that owns the model, no allocation).
  uint32_t EndedCount() const { return ended_count_; }
  InteractionEnd LastEnd() const { return last_end_; }
  /// Adds the current force to d->xfrc_applied at the segment centre. Returns the world force.
  Eigen::Vector3d Apply(mjData* d) const;

  bool Active() const { return leg_ != ForceLeg::kNone; }
  ForceLeg Leg() const { return leg_; }
  /// Force in the parent-joint frame (F_x, 0, F_z), N.
  const Eigen::Vector3d& LocalForce() const { return local_force_; }
  /// |F|, the paper's f_x, N (0 when inactive).
  double Magnitude() const { return Active() ? local_force_.norm() : 0.0; }
  /// f_max of the active segment (hip or knee), N; f_max_hip when inactive.
  double FMax() const;
  /// Segment centre of `leg` in its parent-joint frame (x, z), m.
  Eigen::Vector2d SegmentCentre(const mjData* d, ForceLeg leg) const;
  /// Unit world vector along which the segment centre moves for increasing local x.
  Eigen::Vector3d ArcTangentWorld(const mjData* d, ForceLeg leg) const;
  const InteractionForceConfig& Config() const { return config_; }

 private:
  struct Segment {
    int site = -1, joint = -1, parent_body = -1, body = -1;
    double radius = 0, theta_xmin = 0, theta_xmax = 0;
  };
  const Segment& Seg(ForceLeg leg) const { return segments_[static_cast<int>(leg)]; }
  void End(InteractionEnd why);

  InteractionForceConfig config_;
  std::array<Segment, 4> segments_;
  ForceLeg leg_ = ForceLeg::kNone;
  Eigen::Vector2d aim_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d local_force_ = Eigen::Vector3d::Zero();
  double elapsed_ = 0;
  double push_sign_ = 0;  ///< sign of x_aim - x at the start: the side the aim lies on
  uint32_t ended_count_ = 0;
  InteractionEnd last_end_ = InteractionEnd::kNone;
};

}  // namespace exo
