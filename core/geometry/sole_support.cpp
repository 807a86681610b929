#include "core/geometry/sole_support.h"

#include <algorithm>
#include <limits>

namespace exo {

SoleSupport EstimateSoleSupport(const SolePair& feet, double min_total_load) {
  SoleSupport out;
  double total = 0;
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
  for (std::size_t f = 0; f < feet.size(); ++f) {
    const SoleCells& sole = feet[f];
    for (std::size_t c = 0; c < std::min(sole.count, kMaxSoleCells); ++c) {
      const double load = std::max(0.0, sole.load[c]);
      out.foot_load[f] += load;
      moment += load * sole.position[c];
    }
    total += out.foot_load[f];
  }
  out.cop_scale = std::numeric_limits<double>::infinity();
  out.loaded = total > 0 && total >= min_total_load;
  if (!out.loaded) {
    return out;
  }
  out.cop = moment / total;
  std::array<Eigen::Vector2d, 2 * kMaxSoleCells> outline;
  std::size_t n = 0;
  for (std::size_t f = 0; f < feet.size(); ++f) {
    out.foot_loaded[f] = out.foot_load[f] > 0 && out.foot_load[f] >= kSoleLoadShare * total;
    if (!out.foot_loaded[f]) {
      continue;
    }
    for (std::size_t c = 0; c < std::min(feet[f].count, kMaxSoleCells); ++c) {
      outline[n++] = feet[f].position[c];
    }
  }
  out.domain = ConvexPolygon::Hull(outline.data(), n);
  out.centre = out.domain.Centroid();
  out.cop_scale = out.domain.SupportScale(out.cop, out.centre);
  return out;
}

}  // namespace exo
