#pragma once
// Particle swarm optimisation in a box (paper §4.1, Table 6), generic and seeded.
//
//   v ← w v + c1 r1 (p_i − x) + c2 r2 (g − x),  r1, r2 ~ U[0, 1] per particle and dimension
//   v ← clamp(v, ±v_max);  x ← x + v;  x ← clamp(x, lower, upper)
// A particle that hits a bound stops there in that dimension (its velocity component is set
// to 0: an absorbing wall), so every evaluated position lies in the box. Positions start
// uniform in the box, velocities uniform in ±min(v_max, half the box width).
// The paper minimises the fitness f_fit = −f_z and stops at a "termination fitness" of 0.95;
// here Maximize stops as soon as the best value reaches `termination_value` (f_z ≥ 0.95), which
// is the same criterion; Minimize is the mirror image (stops once best ≤ termination_value).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>

namespace exo {

/// Hyper-parameters. Defaults are Table 6's.
struct PsoOptions {
  int particles = 100;
  double inertia = 0.98;      ///< w
  double cognitive = 2.0;     ///< c1, individual learning factor
  double social = 2.0;        ///< c2, social learning factor
  double max_velocity = 0.1;  ///< |v| limit per dimension, in the search space's units
  int max_iterations = 200;   ///< velocity/position updates after the initial evaluation
  std::optional<double> termination_value = 0.95;  ///< stop when the best value reaches it
  uint64_t seed = 1;

  /// Throws std::invalid_argument naming the field when out of range.
  void Validate() const;
};

/// Outcome of one run.
struct PsoResult {
  Eigen::VectorXd best_position;  ///< inside [lower, upper]
  double best_value = 0;          ///< objective at best_position
  int iterations = 0;             ///< updates performed (0: the initial swarm was enough)
  int64_t evaluations = 0;        ///< objective evaluations (particles × (iterations + 1))
  bool terminated = false;        ///< stopped by termination_value
};

/// Evaluates the whole swarm at once: `positions` is dimension × particles (one column per
/// particle); write one value per particle into `values`.
using PsoObjective =
    std::function<void(const Eigen::MatrixXd& positions, Eigen::Ref<Eigen::VectorXd> values)>;
/// Called after every evaluation with the iteration (0 = initial swarm), positions and
/// velocities (tests use it to check bounds and the velocity limit).
using PsoObserver = std::function<void(int iteration, const Eigen::MatrixXd& positions,
                                       const Eigen::MatrixXd& velocities)>;

/// A particle swarm. Stateless between runs: each Maximize/Minimize starts from options.seed,
/// so a run is a pure function of (options, objective, bounds). Any thread.
class ParticleSwarm {
 public:
  /// Throws std::invalid_argument (PsoOptions::Validate).
  explicit ParticleSwarm(PsoOptions options);
  const PsoOptions& options() const { return options_; }

  /// Maximises `objective` over the box [lower, upper] (lower ≤ upper element-wise; equal
  /// bounds pin a dimension). Throws std::invalid_argument on mismatched or inverted bounds.
  PsoResult Maximize(const PsoObjective& objective, const Eigen::VectorXd& lower,
                     const Eigen::VectorXd& upper, const PsoObserver& observer = {}) const;
  /// Minimises `objective`; termination_value is then an upper threshold.
  PsoResult Minimize(const PsoObjective& objective, const Eigen::VectorXd& lower,
                     const Eigen::VectorXd& upper, const PsoObserver& observer = {}) const;

 private:
  PsoOptions options_;
};

}  // namespace exo
