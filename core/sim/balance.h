#pragma once
// Balance quantities of DESIGN.md "Definitions": cart-table ZMP, CoP, support polygon, XCoM,
// the balance flag b (paper §2.1; one-step capturability, core/control/balance_flag.h), and
// Table 11's measure on foot pressure (core/geometry/sole_support.h): the CoP of the sole cells
// in the loaded soles' support domain.

#include <array>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "core/control/balance_flag.h"
#include "core/geometry/convex_polygon.h"
#include "core/geometry/sole_support.h"

namespace exo {

/// Balance state at one instant. World frame, m, m/s, m/s^2.
struct BalanceState {
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< centre of mass c
  Eigen::Vector3d com_vel = Eigen::Vector3d::Zero();  ///< c-dot
  Eigen::Vector3d com_acc = Eigen::Vector3d::Zero();  ///< c-ddot = (sum external F)/m + g
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();  ///< cart-table ZMP c_xy - c_z c̈_xy/(c̈_z + g)
  Eigen::Vector2d cop = Eigen::Vector2d::Zero();  ///< centre of pressure of ground contacts
  Eigen::Vector2d xcom = Eigen::Vector2d::Zero();  ///< extrapolated CoM c + ċ/ω0 (Hof 2005)
  ConvexPolygon support;                           ///< hull of loaded ground contacts
  Eigen::Vector2d support_centre = Eigen::Vector2d::Zero();  ///< polygon centroid
  double zmp_margin = 0;    ///< signed distance ZMP to the polygon edge (+ inside), m
  double xcom_margin = 0;   ///< margin of stability: signed distance of the XCoM, m
  double support_scale = 0;  ///< SupportScale of the cart-table ZMP about the centroid
  /// Table 11 (foot pressure, core/geometry/sole_support.h): the CoP of the sole cells, the
  /// hull of the loaded soles' outlines, its centroid and the CoP's gauge in it. A model
  /// without the sole cells (inline test models) uses the contact CoP and `support` instead.
  Eigen::Vector2d sole_cop = Eigen::Vector2d::Zero();
  ConvexPolygon sole_support;
  Eigen::Vector2d sole_support_centre = Eigen::Vector2d::Zero();
  double cop_support_scale = 0;  ///< <= k / 100: the CoP is inside Table 11's k % domain
  double normal_force = 0;   ///< total ground normal force, N
  int support_points = 0;    ///< loaded contact points in the hull input
  double capture_distance = 0;  ///< how far out the XCoM may lie with b = 1 (CaptureDistance), m
  bool zmp_inside_raw = false;  ///< ZMP inside the polygon this instant
  bool zmp_inside = false;      ///< zmp_inside_raw debounced (the observation's element 104)
  bool balanced_raw = false;    ///< one step can still capture the body (Capturable) this instant
  bool balanced = false;        ///< b: balanced_raw debounced (DESIGN: jumps when contacts change)
};

/// The sole cells of the model, [foot: 0 right, 1 left][cell]: sites at the sole's corners, each
/// with a touch sensor (the pressure of that cell, N).
inline constexpr std::array<std::array<const char*, 4>, 2> kSoleCellSites = {{
    {"right_heel_lateral", "right_heel_medial", "right_toe_lateral", "right_toe_medial"},
    {"left_heel_lateral", "left_heel_medial", "left_toe_lateral", "left_toe_medial"}}};

/// Settings of the balance estimate.
struct BalanceConfig {
  double load_threshold_n = 5.0;  ///< a contact point carries load above this normal force;
                                  ///< the soles are loaded (Table 11) from this total on
  int debounce_ticks = 2;         ///< a flag follows its raw value after this many estimates
  CaptureConfig capture;          ///< the capture region that defines b
};

/// Computes BalanceState from a MuJoCo state after mj_forward/mj_step. Ground = every geom of
/// the world body. Works for any model (tests use inline MJCF). The sole cells are the sites
/// kSoleCellSites with a touch sensor each (resources/model/exo_human.xml); a model without all
/// of them falls back to the contacts for Table 11. Update() never allocates; one instance per
/// simulation, used by the thread that steps it.
class BalanceEstimator {
 public:
  explicit BalanceEstimator(const mjModel* m, BalanceConfig config = {});

  /// New estimate (refreshes d->subtree_linvel). `applied_force` is the sum of external forces (N, world) other than the
  /// contacts and gravity, e.g. perturbations and body-weight support, needed for c̈ without
  /// numerical differentiation: m c̈ = sum of contact forces + applied + m g.
  const BalanceState& Update(const mjModel* m, mjData* d,
                             const Eigen::Vector3d& applied_force);
  /// Starts the flags afresh (episode reset): the next Update takes their raw values.
  void Reset();
  /// Latest estimate.
  const BalanceState& State() const { return state_; }

 private:
  BalanceConfig config_;
  double total_mass_;
  BalanceState state_;
  bool has_sole_cells_ = false;
  std::array<std::array<int, 4>, 2> sole_site_{};    ///< site ids
  std::array<std::array<int, 4>, 2> sole_sensor_{};  ///< sensordata address of the touch sensor
  DebouncedFlag zmp_inside_;
  DebouncedFlag balanced_;
};

}  // namespace exo
