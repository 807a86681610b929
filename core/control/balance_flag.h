#pragma once
// The balance flag b of paper §2.1, shared by both backends (MuJoCo and the CAN bus).
//
// Decision (docs/decisions/balance-flag.md; "b must carry information", docs/architecture.md):
// b is one-step capturability of the linear inverted pendulum (Koolen et al. 2012), not "the
// cart-table ZMP inside the support polygon". The walk of this model and of its reference clip
// keeps the cart-table ZMP outside the loaded soles most of the time (models/bdmg/MODEL_CARD.md,
// "b and the ZMP figure"), so a ZMP-based b was 0 in 98.8 % of steady walking and told nothing.
// Capturability asks the question b is for: can one step still stop the body?
//
// - The XCoM ξ = c + ċ/ω0 (Hof 2005) is the point the CoM would come to rest over.
// - With the CoP held at the polygon point nearest ξ, ξ drifts away from the polygon as
//   e^{ω0 t}: after a recovery step's swing time T it lies d·e^{ω0 T} outside, d = −margin.
// - The step catches it if that is within the step's reach R of the polygon's edge. So
//   b = 1 ⇔ a loaded polygon exists and margin ≥ −R·e^{−ω0 T} (the capture distance).
// - R and T are physiological: R = the model's leg length (hip to sole, 0.88 m), T = 0.2 s, a
//   fast reactive swing. They were chosen after the walk's XCoM margins had been looked at, so
//   the model card gives the share of b = 0 for other capture distances too. No loaded contact
//   (a flight phase, a fall) is b = 0.
// The cart-table ZMP is still what Table 11's proportions use, and its in-polygon flag
// (`zmp_inside`) is still the observation's element 104.

#include "core/geometry/convex_polygon.h"

namespace exo {

/// The one-step capture region's two parameters.
struct CaptureConfig {
  double step_reach_m = 0.88;  ///< recovery step length from the polygon edge, m (leg length)
  double step_time_s = 0.2;    ///< swing time of a recovery step, s
};

/// How far outside the support polygon (m) the XCoM may lie and still be caught by one step:
/// R·e^{−ω0·T}. `omega0` = √(g/l), 1/s, l the CoM height.
double CaptureDistance(double omega0, const CaptureConfig& config);

/// b before debouncing: the polygon is not empty and `xcom_margin_m` (signed distance of the
/// XCoM to the polygon edge, + inside, m) ≥ −CaptureDistance.
bool Capturable(const ConvexPolygon& support, double xcom_margin_m, double omega0,
                const CaptureConfig& config);

/// A flag that follows its raw value once `ticks` estimates in a row disagree with it (DESIGN:
/// b jumps for a tick when contacts change). No allocation; one instance per estimator.
class DebouncedFlag {
 public:
  explicit DebouncedFlag(int ticks = 2) : ticks_(ticks) {}

  /// Starts afresh: the next Update takes its raw value at once.
  void Reset() {
    fresh_ = true;
    disagree_ = 0;
  }
  /// One estimate; returns the debounced value.
  bool Update(bool raw) {
    if (fresh_ || raw == value_ || ++disagree_ >= ticks_) {
      value_ = raw;
      fresh_ = false;
      disagree_ = 0;
    }
    return value_;
  }

 private:
  int ticks_;
  int disagree_ = 0;
  bool fresh_ = true;
  bool value_ = false;
};

}  // namespace exo
