#pragma once
// The reference gait's own balance, from its kinematics alone: the clip played on the model
// without physics, one cycle. Where would its cart-table ZMP (DESIGN.md) lie, and where the ZMP
// of its full dynamics, i.e. where the CoP would have to be for the ground to produce this
// motion? The two differ by the centroidal angular-momentum rate, |L̇_xy| / (m (g + c̈_z)).
// Issue 2's b and issue 3's ZMP figure depend on that difference being small (model card,
// "b and the ZMP figure"); `exobalance-cli reference-dynamics` prints it for any change to the
// reference or the model.

#include <string>

#include "core/gait/reference_gait.h"

namespace exo {

/// How to play the reference. The hold_* switches keep a joint group at its cycle mean, to see
/// where the angular momentum comes from.
struct ReferenceDynamicsOptions {
  int samples = 1200;               ///< phases over the cycle (velocities by central differences)
  bool hold_arms = false;           ///< shoulders, elbows, wrists
  bool hold_trunk = false;          ///< chest, neck
  bool hold_leg_frontal = false;    ///< hip x and z, ankle x and z (everything but the sagittal legs)
  bool hold_root_rotation = false;  ///< the pelvis keeps phase 0's orientation
  /// A sole corner (heel and toe sites) bears load when it is within this height of the lowest
  /// one, m: the clip's feet float or sink by millimetres.
  double contact_height_m = 0.015;
};

/// Median, 75th and 90th percentile over the cycle's samples.
struct Quantiles {
  double median = 0, p75 = 0, p90 = 0;
};

/// Result of AnalyseReferenceDynamics. Distances in m, shares in % of the samples.
struct ReferenceDynamics {
  Quantiles offset_m;    ///< |cart-table ZMP − full-dynamics ZMP|
  Quantiles sagittal_m;  ///< its x part (from L̇_y)
  Quantiles lateral_m;   ///< its y part (from L̇_x)
  double cart_table_inside_pct = 0;  ///< cart-table ZMP inside the hull of the loaded corners
  double dynamic_inside_pct = 0;     ///< full-dynamics ZMP inside it
  Quantiles cart_table_margin_m;     ///< signed distance of the cart-table ZMP to its edge (+ inside)
  Quantiles dynamic_margin_m;        ///< the same of the full-dynamics ZMP
  double mass_kg = 0;                ///< the model's total mass
};

/// Plays one cycle of `gait` on the MJCF model at `model_path` (no physics: positions only).
/// Throws std::runtime_error if the model does not load or lacks one of the 30 joints or the
/// sole corner sites, and std::invalid_argument for fewer than 8 samples.
ReferenceDynamics AnalyseReferenceDynamics(const std::string& model_path, const ReferenceGait& gait,
                                           const ReferenceDynamicsOptions& options = {});

}  // namespace exo
