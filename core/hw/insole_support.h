#pragma once
// Balance quantities from the exoskeleton's own sensors (paper §6, the hardware path): the
// pressure insoles give the centre of pressure and the support polygon, the cuff force sensors
// the interaction force. There is no IMU and no ankle encoder on this bus, so the feet are
// placed by a sagittal leg model from the measured hip and knee angles, flat on the ground and
// pointing forward, in a ground frame that follows the pelvis (x forward, y left, origin under
// the pelvis at x = pelvis_x from leg odometry). DESIGN.md "ZMP": which point each number is:
//  - CoP: pressure-weighted mean of all insole cells (what insoles measure); with the support
//    domain of the loaded soles it is Table 11's measure (core/geometry/sole_support.h, the
//    same function as the simulation's sole cells).
//  - ZMP: the CoP stands in (the cart-table ZMP needs the centre-of-mass acceleration, i.e. an
//    IMU). With ground contact only, the CoP cannot leave the support polygon, so b built on
//    it reads 1 whenever a foot is loaded: on this bus b carries no balance information.
//  - XCoM: pelvis (as the centre of mass) + pelvis odometry velocity / ω0, ω0 = √(g / height).
// Pure functions and fixed-size types: the control tick calls them without allocating.

#include <Eigen/Core>
#include <array>

#include "core/geometry/convex_polygon.h"
#include "core/geometry/sole_support.h"
#include "core/hw/canopen_master.h"
#include "core/hw/drive_config.h"
#include "core/metrics/clinical_limits.h"
#include "core/metrics/sample.h"

namespace exo::hw {

/// Sagittal leg model. Defaults: the human-exoskeleton MJCF (resources/model/exo_human.xml);
/// on a patient, the thigh and shank lengths of the patient record.
struct LegGeometry {
  double hip_half_width_m = 0.084887;   ///< lateral offset of each hip from the pelvis centre
  double thigh_m = 0.421546;            ///< hip to knee
  double shank_m = 0.40987;             ///< knee to ankle
  double ankle_height_m = 0.05;         ///< ankle joint above the sole
  double heel_behind_ankle_m = 0.0435;  ///< heel edge (insole x = 0) behind the ankle joint
};

/// Ankle relative to its hip in the sagittal plane (x forward, z up), m; angles in the model
/// convention (core/gait/joints.h: hip_y > 0 swings the thigh backward, knee_y > 0 flexes).
Eigen::Vector2d AnkleFromHip(double hip_y, double knee_y, const LegGeometry& g);

/// Insole cell positions of the configuration, per foot [0 right, 1 left], in the foot frame
/// (x forward from the heel, y left).
struct InsoleLayout {
  std::array<bool, 2> present{};
  std::array<int, 2> cells{};
  std::array<std::array<Eigen::Vector2d, kMaxInsoleCells>, 2> position{};
  static InsoleLayout FromConfig(const HwConfig& config);
};

static_assert(kMaxInsoleCells <= kMaxSoleCells, "an insole's cells are a sole's cells");

/// Centre of pressure and support polygon of one instant.
struct InsoleSupport {
  Eigen::Vector2d cop = Eigen::Vector2d::Zero();     ///< ground frame, m; (0, 0) when unloaded
  SoleSupport sole;  ///< Table 11: CoP in the loaded insoles' outlines (sole.cop is `cop`)
  ConvexPolygon support;                             ///< hull of the loaded cells
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< support polygon centroid
  std::array<double, 2> foot_load_kpa{};             ///< sum of cell pressures [right, left]
  int loaded_cells = 0;
  bool loaded = false;  ///< at least one cell above the threshold
};

/// CoP over all cells of the valid insoles; support polygon over the cells above
/// `load_threshold_kpa`; Table 11's domain over the outlines (all cells) of the insoles that carry
/// at least kSoleLoadShare of the load, once both carry `load_threshold_kpa` in all.
/// `heel_xy` is the ground-frame position of each foot's insole origin.
InsoleSupport EstimateInsoleSupport(const InsoleLayout& layout, const SensorActuals& readings,
                                    const std::array<Eigen::Vector2d, 2>& heel_xy,
                                    double load_threshold_kpa);

/// Largest force a cuff frame can carry (i16 × 0.1 N); an overloaded cuff reports at least this.
inline constexpr double kCuffFullScaleN = 3276.7;

/// The interaction force read from the cuffs.
struct CuffInteraction {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< segment joint frame, N
  double magnitude = 0;                             ///< |F|, the paper's f_x, N
  double f_max = kFMaxHipN;
  ForceLeg leg = ForceLeg::kNone;  ///< most loaded cuff when |F| >= the activity threshold
  bool overload = false;           ///< a cuff reported overload (magnitude >= full scale)
  int faulty = 0;                  ///< cuffs reporting a sensor fault (left out)
};

/// The most loaded valid, fault-free cuff. Below `active_force_n` (f_min) there is no
/// interaction (leg kNone) but the force is still reported.
CuffInteraction EstimateCuffInteraction(const SensorActuals& readings, double active_force_n);

}  // namespace exo::hw
