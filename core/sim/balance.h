#pragma once
// Balance quantities of DESIGN.md "Definitions": cart-table ZMP, CoP, support polygon, XCoM,
// and the balance flag b (paper §2.1; one-step capturability, core/control/balance_flag.h).

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "core/control/balance_flag.h"
#include "core/geometry/convex_polygon.h"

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
  double support_scale = 0;  ///< SupportScale of the ZMP about the centroid (Table 11)
  double normal_force = 0;   ///< total ground normal force, N
  int support_points = 0;    ///< loaded contact points in the hull input
  double capture_distance = 0;  ///< how far out the XCoM may lie with b = 1 (CaptureDistance), m
  bool zmp_inside_raw = false;  ///< ZMP inside the polygon this instant
  bool zmp_inside = false;      ///< zmp_inside_raw debounced (the observation's element 104)
  bool balanced_raw = false;    ///< one step can still capture the body (Capturable) this instant
  bool balanced = false;        ///< b: balanced_raw debounced (DESIGN: jumps when contacts change)
};

/// Settings of the balance estimate.
struct BalanceConfig {
  double load_threshold_n = 5.0;  ///< a contact point carries load above this normal force
  int debounce_ticks = 2;         ///< a flag follows its raw value after this many estimates
  CaptureConfig capture;          ///< the capture region that defines b
};

/// Computes BalanceState from a MuJoCo state after mj_forward/mj_step. Ground = every geom of
/// the world body. Works for any model (tests use inline MJCF). Update() never allocates; one
/// instance per simulation, used by the thread that steps it.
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
  DebouncedFlag zmp_inside_;
  DebouncedFlag balanced_;
};

}  // namespace exo
