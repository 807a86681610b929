#include "app/cli/json_output.h"

namespace exo::cli {

nlohmann::json SupportJson(const std::array<double, 5>& pct) {
  nlohmann::json j;
  for (std::size_t i = 0; i < kSupportLevels.size(); ++i) j[std::to_string(kSupportLevels[i])] = pct[i];
  return j;
}

nlohmann::json PerJointJson(const std::array<double, 4>& v) {
  nlohmann::json j;
  for (std::size_t e = 0; e < kExoJointCount; ++e) j[std::string(kExoJointKeys[e])] = v[e];
  return j;
}

nlohmann::json SessionJson(const app::SimulatedSessionResult& r, const std::string& controller) {
  const SessionMetrics& m = r.metrics;
  nlohmann::json j;
  j["controller"] = controller;
  j["outcome"] = SessionOutcomeName(r.outcome);
  j["seconds_simulated"] = r.seconds_simulated;
  j["distance_m"] = m.distance_m;
  j["mean_speed_mps"] = m.mean_speed_mps;
  j["fell"] = r.fell;
  j["gait_cycles"] = m.gait_cycles;
  j["touchdowns"] = r.touchdowns;
  j["zmp_support_pct"] = SupportJson(m.support_pct);  // Table 11: the CoP of the sole pressure
  j["cart_table_zmp_support_pct"] = SupportJson(m.cart_table_support_pct);
  j["tracking_error_rad"] = PerJointJson(m.tracking_error_rad);
  j["dtw"] = {{"distance", PerJointJson(m.dtw.distance)},
              {"window_samples", m.dtw.window ? nlohmann::json(*m.dtw.window) : nlohmann::json()},
              {"samples", m.dtw.samples}};
  if (m.dtw_span) {
    j["dtw_span"] = {{"t0_s", m.dtw_span->t0_s}, {"t1_s", m.dtw_span->t1_s},
                     {"distance", PerJointJson(m.dtw_span_result.distance)},
                     {"window_samples", m.dtw_span_result.window ? nlohmann::json(*m.dtw_span_result.window) : nlohmann::json()},
                     {"samples", m.dtw_span_result.samples}};
  }
  j["imbalance_s"] = m.imbalance_s;
  j["peak_interaction_force_n"] = m.peak_force_n;
  j["peak_wearer_force_n"] = m.peak_wearer_force_n;  // the cuffs' share of the wearer's own torque
  j["realtime_factor"] = r.wall_seconds > 0 ? r.seconds_simulated / r.wall_seconds : 0.0;
  if (!r.frames.empty()) j["frames"] = r.frames;
  return j;
}

}  // namespace exo::cli
