#include "ui/report/trial_comparison.h"

#include <algorithm>
#include <stdexcept>

#include "core/metrics/metrics_accumulator.h"

namespace exo::report {
namespace {

// the paper's controllers first, in the order of its tables
constexpr const char* kPreferredOrder[] = {"position", "admittance", "bdmg", "optimal"};

int Rank(const std::string& name) {
  for (int i = 0; i < 4; ++i) {
    if (name == kPreferredOrder[i]) return i;
  }
  return 4;
}

}  // namespace

Stat summarise(const std::vector<double>& values) {
  Stat s;
  double sum = 0;
  for (double v : values) {
    if (std::isfinite(v)) {
      sum += v;
      ++s.n;
    }
  }
  if (s.n == 0) return s;
  s.mean = sum / s.n;
  double lo = INFINITY, hi = -INFINITY;
  for (double v : values) {
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (lo == hi) s.mean = lo;  // identical trials: no rounding noise in the mean or the sd
  if (s.n < 2) return s;
  if (lo == hi) {
    s.sd = 0;
    return s;
  }
  double sq = 0;
  for (double v : values) {
    if (std::isfinite(v)) sq += (v - s.mean) * (v - s.mean);
  }
  s.sd = std::sqrt(sq / (s.n - 1));
  return s;
}

const TrialResult* TrialComparison::plotTrial(const std::string& controller) const {
  for (const TrialResult& t : trials) {
    if (t.controller == controller) return &t;
  }
  return nullptr;
}

TrialComparison compareTrials(std::vector<TrialInput> inputs, const MetricsOptions& options) {
  if (inputs.empty()) throw std::invalid_argument("a trial report needs at least one session");
  TrialComparison c;
  c.options = options;
  for (TrialInput& in : inputs) {
    TrialResult t;
    t.session_id = in.session_id;
    t.controller = in.controller;
    t.protocol = in.protocol;
    t.patient = in.patient;
    t.status = in.status;
    t.body_weight_support_pct = in.body_weight_support_pct;
    t.seed = in.seed;
    t.fell = in.fell;
    t.metrics = ComputeMetrics(in.samples, options);
    t.foot_pressure = std::any_of(in.samples.begin(), in.samples.end(),
                                  [](const Sample& x) { return !std::isnan(x.cop_support_scale); });
    if (options.dtw_span && !in.samples.empty()) {
      // one control period of slack: the last tick may fall just short of t1
      const double dt = in.samples.size() > 1 ? in.samples[1].time_s - in.samples[0].time_s : 0;
      t.covers_span = in.samples.front().time_s <= options.dtw_span->t0_s + dt &&
                      in.samples.back().time_s >= options.dtw_span->t1_s - dt;
    }
    t.samples = std::move(in.samples);
    if (c.trials.empty()) {
      c.dtw_window = t.metrics.dtw.window;
    } else if (t.metrics.dtw.window != c.dtw_window) {
      c.dtw_window_varies = true;
    }
    c.trials.push_back(std::move(t));
  }

  std::vector<std::string> names;
  for (const TrialResult& t : c.trials) {
    if (std::find(names.begin(), names.end(), t.controller) == names.end()) {
      names.push_back(t.controller);
    }
  }
  std::stable_sort(names.begin(), names.end(),
                   [](const std::string& a, const std::string& b) { return Rank(a) < Rank(b); });

  for (const std::string& name : names) {
    ControllerSummary s;
    s.controller = name;
    std::vector<double> duration, distance, imbalance, peak, above, r_peak, r_settle, r_impulse;
    std::array<std::vector<double>, kSupportLevels.size()> support, cart_table_support;
    std::array<std::vector<double>, kExoJointCount> tracking, dtw, dtw_per, dtw_span;
    for (const TrialResult& t : c.trials) {
      if (t.controller != name) continue;
      const SessionMetrics& m = t.metrics;
      s.sessions.push_back(t.session_id);
      s.falls += t.fell ? 1 : 0;
      duration.push_back(m.duration_s);
      distance.push_back(m.distance_m);
      imbalance.push_back(m.duration_s > 0 ? 100.0 * m.imbalance_s / m.duration_s : NAN);
      peak.push_back(m.peak_force_n);
      above.push_back(m.above_threshold_s);
      for (std::size_t k = 0; k < kSupportLevels.size(); ++k) {
        support[k].push_back(m.samples > 0 && t.foot_pressure ? m.support_pct[k] : NAN);
        cart_table_support[k].push_back(m.samples > 0 ? m.cart_table_support_pct[k] : NAN);
      }
      for (std::size_t e = 0; e < kExoJointCount; ++e) {
        tracking[e].push_back(m.samples > 0 ? m.tracking_error_rad[e] : NAN);
        dtw[e].push_back(m.dtw.samples > 0 ? m.dtw.distance[e] : NAN);
        dtw_per[e].push_back(m.dtw.samples > 0 ? m.dtw.distance[e] / m.dtw.samples : NAN);
        dtw_span[e].push_back(t.covers_span && m.dtw_span_result.samples > 0
                                  ? m.dtw_span_result.distance[e]
                                  : NAN);
      }
      for (const ForceResponse& r : m.force_responses) {
        ++s.episodes;
        r_peak.push_back(r.peak_n);
        r_impulse.push_back(r.impulse_ns);
        if (r.settled) {
          ++s.settled_episodes;
          r_settle.push_back(r.settle_s);
        }
      }
    }
    s.duration_s = summarise(duration);
    s.distance_m = summarise(distance);
    s.imbalance_pct = summarise(imbalance);
    s.session_peak_force_n = summarise(peak);
    s.session_above_threshold_s = summarise(above);
    for (std::size_t k = 0; k < kSupportLevels.size(); ++k) {
      s.support_pct[k] = summarise(support[k]);
      s.cart_table_support_pct[k] = summarise(cart_table_support[k]);
    }
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      s.tracking_error_rad[e] = summarise(tracking[e]);
      s.dtw_rad[e] = summarise(dtw[e]);
      s.dtw_per_sample_rad[e] = summarise(dtw_per[e]);
      s.dtw_span_rad[e] = summarise(dtw_span[e]);
    }
    s.response_peak_n = summarise(r_peak);
    s.response_settle_s = summarise(r_settle);
    s.response_impulse_ns = summarise(r_impulse);
    c.controllers.push_back(std::move(s));
  }
  return c;
}

}  // namespace exo::report
