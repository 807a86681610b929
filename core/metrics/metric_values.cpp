#include "core/metrics/metric_values.h"

#include <algorithm>
#include <string>

namespace exo {
namespace {

double Band(const std::optional<std::size_t>& window) {
  return window ? static_cast<double>(*window) : -1.0;
}

}  // namespace

std::vector<MetricValue> ToMetricValues(const SessionMetrics& m) {
  std::vector<MetricValue> rows;
  rows.reserve(64 + 4 * m.force_responses.size());
  auto add = [&rows](std::string name, double value, const char* unit) {
    rows.push_back({std::move(name), value, unit});
  };
  auto joint = [](const char* prefix, std::size_t j) {
    return std::string(prefix) + std::string(kExoJointKeys[j]);
  };

  add("samples", static_cast<double>(m.samples), "count");
  add("duration", m.duration_s, "s");
  for (std::size_t k = 0; k < kSupportLevels.size(); ++k) {
    add("support_pct_" + std::to_string(kSupportLevels[k]), m.support_pct[k], "%");
  }
  for (std::size_t k = 0; k < kSupportLevels.size(); ++k) {
    add("cart_table_support_pct_" + std::to_string(kSupportLevels[k]), m.cart_table_support_pct[k],
        "%");
  }
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    add(joint("tracking_error_", j), m.tracking_error_rad[j], "rad");
  }
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    add(joint("dtw_", j), m.dtw.distance[j], "rad");
  }
  add("dtw_band", Band(m.dtw.window), "samples");
  add("dtw_samples", static_cast<double>(m.dtw.samples), "count");
  if (m.dtw_span) {
    add("dtw_span_t0", m.dtw_span->t0_s, "s");
    add("dtw_span_t1", m.dtw_span->t1_s, "s");
    add("dtw_span_samples", static_cast<double>(m.dtw_span_result.samples), "count");
    if (m.dtw_span_result.samples > 0) {
      add("dtw_span_band", Band(m.dtw_span_result.window), "samples");
      for (std::size_t j = 0; j < kExoJointCount; ++j) {
        add(joint("dtw_span_", j), m.dtw_span_result.distance[j], "rad");
      }
    }
  }
  add("time_in_imbalance", m.imbalance_s, "s");
  add("imbalance_pct", m.duration_s > 0 ? 100.0 * m.imbalance_s / m.duration_s : 0.0, "%");
  add("falls", m.falls, "count");
  add("abnormal_events", m.abnormal_events, "count");
  add("abnormal_ticks", m.abnormal_ticks, "count");
  add("corrected_events", m.corrected_events, "count");
  add("corrected_ticks", m.corrected_ticks, "count");
  add("safety_hold_events", m.safety_hold_events, "count");
  add("safety_hold_ticks", m.safety_hold_ticks, "count");
  add("peak_force", m.peak_force_n, "N");
  add("peak_wearer_force", m.peak_wearer_force_n, "N");
  add("force_above_threshold_events", m.above_threshold_events, "count");
  add("time_above_force_threshold", m.above_threshold_s, "s");

  const auto& responses = m.force_responses;
  const auto settled = std::count_if(responses.begin(), responses.end(),
                                     [](const ForceResponse& r) { return r.settled; });
  add("force_responses", static_cast<double>(responses.size()), "count");
  add("force_responses_unsettled", static_cast<double>(responses.size() - settled), "count");
  add("force_responses_dropped", static_cast<double>(m.force_responses_dropped), "count");
  if (!responses.empty()) {
    double peak_sum = 0, peak_max = 0, impulse_sum = 0, settle_sum = 0, settle_max = 0;
    for (const ForceResponse& r : responses) {
      peak_sum += r.peak_n;
      peak_max = std::max(peak_max, r.peak_n);
      impulse_sum += r.impulse_ns;
      if (r.settled) {
        settle_sum += r.settle_s;
        settle_max = std::max(settle_max, r.settle_s);
      }
    }
    const double count = static_cast<double>(responses.size());
    add("force_response_peak_mean", peak_sum / count, "N");
    add("force_response_peak_max", peak_max, "N");
    if (settled > 0) {
      add("force_response_settle_mean", settle_sum / static_cast<double>(settled), "s");
      add("force_response_settle_max", settle_max, "s");
    }
    add("force_response_impulse_mean", impulse_sum / count, "N s");
  }
  for (std::size_t i = 0; i < responses.size(); ++i) {
    const std::string prefix = "force_response_" + std::to_string(i + 1) + "_";
    add(prefix + "start", responses[i].start_s, "s");
    add(prefix + "peak", responses[i].peak_n, "N");
    if (responses[i].settled) {
      add(prefix + "settle", responses[i].settle_s, "s");
    }
    add(prefix + "impulse", responses[i].impulse_ns, "N s");
  }
  add("distance", m.distance_m, "m");
  add("mean_speed", m.mean_speed_mps, "m/s");
  add("gait_cycles", m.gait_cycles, "count");
  add("series_dropped", static_cast<double>(m.series_dropped), "count");
  return rows;
}

}  // namespace exo
