#pragma once
// One control tick of a session, as recorded and as consumed by the metrics (DESIGN.md
// "A session, as data"). Plain value type: no allocation, trivially copyable.

#include <array>
#include <cstdint>

#include "core/gait/joints.h"

namespace exo {

/// Which segment carries the interaction force (paper §2.1's F): 0 right thigh, 1 left thigh,
/// 2 right shank, 3 left shank; kNone when no interaction force is active.
enum class ForceLeg : int8_t { kNone = -1, kRightThigh = 0, kLeftThigh = 1, kRightShank = 2,
                               kLeftShank = 3 };

/// Bit flags of a sample.
enum SampleFlags : uint32_t {
  kSampleBalanced = 1u << 0,      ///< b = 1: capturable in one step (core/control/balance_flag.h;
                                  ///< older records hold the ZMP-based b here:
                                  ///< docs/decisions/balance-flag.md)
  kSampleAbnormal = 1u << 1,      ///< recognizer flagged the controller's command
  kSampleCorrected = 1u << 2,     ///< the corrector replaced the command
  kSamplePerturbed = 1u << 3,     ///< a perturbation force acted during this tick
  kSampleFallen = 1u << 4,        ///< fall detected (DESIGN.md "Fall")
  kSampleSafetyHold = 1u << 5,    ///< the safety supervisor overrode the command
  kSampleZmpInside = 1u << 6,     ///< cart-table ZMP inside the support polygon (debounced)
  /// |F| above the session's safety threshold (older records never set it:
  /// docs/decisions/safety-supervisor.md)
  kSampleForceAboveThreshold = 1u << 7,
};

/// One tick. Positions are world frame (m) unless stated; angles rad, model convention
/// (core/gait/joints.h). Exo arrays are indexed by ExoJoint.
struct Sample {
  double time_s = 0;                              ///< session time
  double phase = 0;                               ///< reference gait phase in [0, 1)
  std::array<double, kExoJointCount> q{};         ///< measured exo joint angles
  std::array<double, kExoJointCount> q_ref{};     ///< reference (physiological) angles
  std::array<double, kExoJointCount> command{};   ///< commanded target angles sent to drives
  std::array<double, 2> zmp{};                    ///< cart-table ZMP (x, y)
  std::array<double, 2> cop{};  ///< centre of pressure of the sole cells (x, y): Table 11's
                                ///< point (records before schema 4: of the ground contacts)
  std::array<double, 2> support_centre{};         ///< support polygon centroid (x, y)
  double zmp_support_scale = 0;  ///< gauge of the cart-table ZMP in the polygon: <= k/100
                                 ///< inside k %
  double cop_support_scale = 0;  ///< Table 11: gauge of the CoP in the loaded soles' domain
                                 ///< (core/geometry/sole_support.h); NaN in records before
                                 ///< schema 4, +inf without a loaded sole
  double zmp_margin_m = 0;       ///< signed distance ZMP to polygon edge, + inside
  double xcom_margin_m = 0;      ///< margin of stability of the XCoM, + inside
  int support_points = 0;        ///< loaded contact points in the hull
  double pelvis_x_m = 0;         ///< pelvis forward position
  double pelvis_z_m = 0;         ///< pelvis height
  std::array<double, 3> force{};  ///< interaction force (N), segment's joint frame
  double force_n = 0;             ///< |force|, the paper's f_x, as it stands at the end of the
                                  ///< tick: an interaction that starts and ends within one tick
                                  ///< shows only in kSamplePerturbed and the session events
  ForceLeg force_leg = ForceLeg::kNone;
  /// the cuffs' share of the wearer's own hip and knee torque (WearerCuffForceN), N: with
  /// force_n, what the cuffs measure; not stored in the samples table (the session's peak is)
  double wearer_force_n = 0;
  uint32_t flags = 0;             ///< SampleFlags

  bool balanced() const { return flags & kSampleBalanced; }     ///< b
  bool zmp_inside() const { return flags & kSampleZmpInside; }
};

}  // namespace exo
