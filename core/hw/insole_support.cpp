#include "core/hw/insole_support.h"

#include <algorithm>
#include <cmath>

namespace exo::hw {

Eigen::Vector2d AnkleFromHip(double hip_y, double knee_y, const LegGeometry& g) {
  // R_y(θ) (0, 0, -L) = (-L sin θ, -L cos θ) in (x, z): θ > 0 swings the segment backward
  const double shank_angle = hip_y + knee_y;
  return {-g.thigh_m * std::sin(hip_y) - g.shank_m * std::sin(shank_angle),
          -g.thigh_m * std::cos(hip_y) - g.shank_m * std::cos(shank_angle)};
}

InsoleLayout InsoleLayout::FromConfig(const HwConfig& config) {
  InsoleLayout l;
  for (const SensorNodeConfig& s : config.sensors) {
    if (s.kind != SensorKind::kInsole || s.slot < 0 || s.slot > 1) {
      continue;
    }
    const auto foot = static_cast<std::size_t>(s.slot);
    l.present[foot] = true;
    l.cells[foot] = std::min<int>(s.cells, kMaxInsoleCells);
    for (int c = 0; c < l.cells[foot] && c < static_cast<int>(s.cell_positions_m.size()); ++c) {
      l.position[foot][c] = {s.cell_positions_m[c][0], s.cell_positions_m[c][1]};
    }
  }
  return l;
}

InsoleSupport EstimateInsoleSupport(const InsoleLayout& layout, const SensorActuals& readings,
                                    const std::array<Eigen::Vector2d, 2>& heel_xy,
                                    double load_threshold_kpa) {
  InsoleSupport out;
  std::array<Eigen::Vector2d, 2 * kMaxInsoleCells> loaded;
  std::size_t n = 0;
  SolePair soles;
  for (std::size_t foot = 0; foot < 2; ++foot) {
    if (!layout.present[foot] || !readings.insole_valid[foot]) {
      continue;
    }
    soles[foot].count = static_cast<std::size_t>(layout.cells[foot]);
    for (int c = 0; c < layout.cells[foot]; ++c) {
      const double p = std::max(0.0, readings.insole[foot].pressure_kpa[c]);
      const Eigen::Vector2d at = heel_xy[foot] + layout.position[foot][c];
      soles[foot].position[c] = at;
      soles[foot].load[c] = p;
      out.foot_load_kpa[foot] += p;
      if (p > load_threshold_kpa) {
        loaded[n++] = at;
      }
    }
  }
  out.loaded_cells = static_cast<int>(n);
  out.loaded = n > 0;
  out.sole = EstimateSoleSupport(soles, load_threshold_kpa);
  out.cop = out.sole.cop;
  out.support = ConvexPolygon::Hull(loaded.data(), n);
  out.centre = out.support.Centroid();
  return out;
}

CuffInteraction EstimateCuffInteraction(const SensorActuals& readings, double active_force_n) {
  CuffInteraction out;
  int best = -1;
  double best_magnitude = -1;
  for (int i = 0; i < 4; ++i) {
    if (!readings.cuff_valid[i]) {
      continue;
    }
    const CuffReading& r = readings.cuff[i];
    if (r.status & kCuffSensorFault) {
      ++out.faulty;
      continue;
    }
    double m = std::sqrt(r.force_n[0] * r.force_n[0] + r.force_n[1] * r.force_n[1] +
                         r.force_n[2] * r.force_n[2]);
    if (r.status & kCuffOverload) {
      out.overload = true;
      m = std::max(m, kCuffFullScaleN);
    }
    if (m > best_magnitude) {
      best_magnitude = m;
      best = i;
    }
  }
  if (best < 0) {
    return out;
  }
  const CuffReading& r = readings.cuff[best];
  out.force = {r.force_n[0], r.force_n[1], r.force_n[2]};
  out.magnitude = best_magnitude;
  const auto leg = static_cast<ForceLeg>(best);
  const bool shank = leg == ForceLeg::kRightShank || leg == ForceLeg::kLeftShank;
  out.f_max = shank ? kFMaxKneeN : kFMaxHipN;
  out.leg = best_magnitude >= active_force_n ? leg : ForceLeg::kNone;
  return out;
}

}  // namespace exo::hw
