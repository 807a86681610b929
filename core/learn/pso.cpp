#include "core/learn/pso.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

namespace exo {
namespace {

void Require(bool ok, const char* field, double value, const char* range) {
  if (!ok) {
    std::ostringstream s;
    s << "PSO option " << field << " = " << value << " is out of range " << range;
    throw std::invalid_argument(s.str());
  }
}

}  // namespace

void PsoOptions::Validate() const {
  Require(particles >= 1 && particles <= 100000, "particles", particles, "[1, 100000]");
  Require(std::isfinite(inertia) && inertia >= 0 && inertia <= 2, "inertia", inertia, "[0, 2]");
  Require(std::isfinite(cognitive) && cognitive >= 0, "cognitive", cognitive, ">= 0");
  Require(std::isfinite(social) && social >= 0, "social", social, ">= 0");
  Require(std::isfinite(max_velocity) && max_velocity > 0, "max_velocity", max_velocity, "> 0");
  Require(max_iterations >= 0 && max_iterations <= 10000000, "max_iterations", max_iterations,
          "[0, 1e7]");
  if (termination_value) {
    Require(!std::isnan(*termination_value), "termination_value", *termination_value, "not NaN");
  }
}

ParticleSwarm::ParticleSwarm(PsoOptions options) : options_(options) { options_.Validate(); }

PsoResult ParticleSwarm::Minimize(const PsoObjective& objective, const Eigen::VectorXd& lower,
                                  const Eigen::VectorXd& upper, const PsoObserver& observer) const {
  PsoOptions mirrored = options_;
  if (mirrored.termination_value) mirrored.termination_value = -*mirrored.termination_value;
  const PsoObjective negated = [&objective](const Eigen::MatrixXd& x,
                                            Eigen::Ref<Eigen::VectorXd> v) {
    objective(x, v);
    v = -v;
  };
  PsoResult r = ParticleSwarm(mirrored).Maximize(negated, lower, upper, observer);
  r.best_value = -r.best_value;
  return r;
}

PsoResult ParticleSwarm::Maximize(const PsoObjective& objective, const Eigen::VectorXd& lower,
                                  const Eigen::VectorXd& upper, const PsoObserver& observer) const {
  const Eigen::Index dim = lower.size();
  if (dim == 0 || upper.size() != dim || !lower.allFinite() || !upper.allFinite() ||
      (upper.array() < lower.array()).any()) {
    std::ostringstream s;
    s << "PSO bounds: lower (" << lower.transpose() << ") and upper (" << upper.transpose()
      << ") must be finite, of one non-zero length, lower <= upper";
    throw std::invalid_argument(s.str());
  }
  const PsoOptions& o = options_;
  const int n = o.particles;
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::VectorXd width = upper - lower;
  const Eigen::VectorXd v0 = (0.5 * width).cwiseMin(o.max_velocity);

  Eigen::MatrixXd x(dim, n), v(dim, n);
  for (int i = 0; i < n; ++i) {
    for (Eigen::Index d = 0; d < dim; ++d) {
      x(d, i) = lower[d] + unit(rng) * width[d];
      v(d, i) = (2 * unit(rng) - 1) * v0[d];
    }
  }
  Eigen::VectorXd values(n);
  Eigen::MatrixXd personal = x;
  Eigen::VectorXd personal_value(n);
  PsoResult r;
  r.best_position = x.col(0);
  r.best_value = -std::numeric_limits<double>::infinity();

  const auto evaluate = [&](int iteration) {
    objective(x, values);
    r.evaluations += n;
    for (int i = 0; i < n; ++i) {
      // NaN never wins: an objective that fails somewhere cannot attract the swarm there
      const double f = std::isnan(values[i]) ? -std::numeric_limits<double>::infinity() : values[i];
      if (iteration == 0 || f > personal_value[i]) {
        personal_value[i] = f;
        personal.col(i) = x.col(i);
      }
      if (f > r.best_value) {
        r.best_value = f;
        r.best_position = x.col(i);
      }
    }
    if (observer) observer(iteration, x, v);
  };
  const auto reached = [&] { return o.termination_value && r.best_value >= *o.termination_value; };

  evaluate(0);
  for (int it = 1; it <= o.max_iterations && !reached(); ++it) {
    for (int i = 0; i < n; ++i) {
      for (Eigen::Index d = 0; d < dim; ++d) {
        const double r1 = unit(rng), r2 = unit(rng);
        double vd = o.inertia * v(d, i) + o.cognitive * r1 * (personal(d, i) - x(d, i)) +
                    o.social * r2 * (r.best_position[d] - x(d, i));
        vd = std::clamp(vd, -o.max_velocity, o.max_velocity);
        double xd = x(d, i) + vd;
        if (xd <= lower[d]) {
          xd = lower[d];
          vd = 0;
        } else if (xd >= upper[d]) {
          xd = upper[d];
          vd = 0;
        }
        x(d, i) = xd;
        v(d, i) = vd;
      }
    }
    r.iterations = it;
    evaluate(it);
  }
  r.terminated = reached();
  return r;
}

}  // namespace exo
