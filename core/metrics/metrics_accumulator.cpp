#include "core/metrics/metrics_accumulator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/metrics/dtw.h"

namespace exo {
namespace {

void CountFlag(uint32_t flags, uint32_t last_flags, bool first, uint32_t bit, int& events,
               int& ticks) {
  if (flags & bit) {
    ++ticks;
    if (first || !(last_flags & bit)) {
      ++events;
    }
  }
}

void CheckBand(const std::optional<double>& band_s, const char* name) {
  if (band_s && !(*band_s >= 0)) {
    throw std::invalid_argument(std::string("MetricsOptions.") + name + " = " +
                                std::to_string(*band_s) + " s, expected >= 0 or none");
  }
}

}  // namespace

std::size_t MetricsAccumulator::CapacityFor(double duration_s, double rate_hz) {
  if (!(duration_s >= 0) || !(rate_hz > 0) || !std::isfinite(duration_s * rate_hz)) {
    throw std::invalid_argument("MetricsAccumulator::CapacityFor: duration " +
                                std::to_string(duration_s) + " s at " + std::to_string(rate_hz) +
                                " Hz, expected duration >= 0 and rate > 0");
  }
  return static_cast<std::size_t>(std::ceil(duration_s * rate_hz * 1.05)) + 16;
}

MetricsAccumulator::MetricsAccumulator(std::size_t capacity, MetricsOptions options)
    : options_(std::move(options)), capacity_(capacity), force_detector_(options_.force) {
  CheckBand(options_.session_dtw_band_s, "session_dtw_band_s");
  CheckBand(options_.span_dtw_band_s, "span_dtw_band_s");
  if (options_.dtw_span && !(options_.dtw_span->t1_s >= options_.dtw_span->t0_s)) {
    throw std::invalid_argument("MetricsOptions.dtw_span = [" +
                                std::to_string(options_.dtw_span->t0_s) + ", " +
                                std::to_string(options_.dtw_span->t1_s) + "] s, expected t0 <= t1");
  }
  if (!(options_.force.threshold_n > 0)) {
    throw std::invalid_argument("MetricsOptions.force.threshold_n = " +
                                std::to_string(options_.force.threshold_n) + " N, expected > 0");
  }
  time_.reserve(capacity_);
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    q_[j].reserve(capacity_);
    q_ref_[j].reserve(capacity_);
  }
  responses_.reserve(options_.max_force_responses);
}

MetricsAccumulator::PushStatus MetricsAccumulator::Push(const Sample& s) noexcept {
  const bool first = pushed_ == 0;
  if (first) {
    first_time_ = s.time_s;
    first_x_ = s.pelvis_x_m;
  } else {
    // a sample stands for the interval since the previous one
    if (!s.balanced()) {
      imbalance_s_ += s.time_s - last_time_;
    }
    if (s.flags & kSampleForceAboveThreshold) {
      above_threshold_s_ += s.time_s - last_time_;
    }
    if (s.phase < last_phase_ - 0.5) {
      ++gait_cycles_;
    }
  }
  for (std::size_t k = 0; k < kSupportLevels.size(); ++k) {
    // NaN and +inf (no support) fail the comparison: outside
    const double level = kSupportLevels[k] / 100.0 + kSupportScaleTolerance;
    if (s.cop_support_scale <= level) {
      ++support_count_[k];
    }
    if (s.zmp_support_scale <= level) {
      ++cart_table_support_count_[k];
    }
  }
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    abs_error_sum_[j] += std::abs(s.q[j] - s.q_ref[j]);
  }
  int fallen_ticks = 0;  // falls count events only
  CountFlag(s.flags, last_flags_, first, kSampleFallen, falls_, fallen_ticks);
  CountFlag(s.flags, last_flags_, first, kSampleAbnormal, abnormal_events_, abnormal_ticks_);
  CountFlag(s.flags, last_flags_, first, kSampleCorrected, corrected_events_, corrected_ticks_);
  CountFlag(s.flags, last_flags_, first, kSampleSafetyHold, safety_events_, safety_ticks_);
  int above_threshold_ticks = 0;  // counted as time instead
  CountFlag(s.flags, last_flags_, first, kSampleForceAboveThreshold, above_threshold_events_,
            above_threshold_ticks);
  peak_force_ = std::max(peak_force_, s.force_n);
  peak_wearer_force_ = std::max(peak_wearer_force_, s.wearer_force_n);
  if (const auto closed = force_detector_.Push(s)) {
    if (responses_.size() < responses_.capacity()) {
      responses_.push_back(*closed);  // within the reserved capacity: no allocation
    } else {
      ++responses_dropped_;
    }
  }
  last_time_ = s.time_s;
  last_x_ = s.pelvis_x_m;
  last_phase_ = s.phase;
  last_flags_ = s.flags;
  ++pushed_;

  if (time_.size() >= capacity_) {
    return PushStatus::kSeriesFull;
  }
  time_.push_back(s.time_s);
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    q_[j].push_back(s.q[j]);
    q_ref_[j].push_back(s.q_ref[j]);
  }
  return PushStatus::kOk;
}

DtwSummary MetricsAccumulator::SeriesDtw(std::size_t begin, std::size_t end,
                                         std::optional<double> band_s) const {
  DtwSummary summary;
  summary.samples = end - begin;
  std::optional<std::size_t> band;
  if (band_s) {
    // seconds to samples with the mean period of the compared stretch
    const double period =
        summary.samples > 1 ? (time_[end - 1] - time_[begin]) / double(summary.samples - 1) : 0;
    band = period > 0 ? static_cast<std::size_t>(std::ceil(*band_s / period - 1e-9)) : 0;
  }
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    const std::span<const double> q(q_[j].data() + begin, summary.samples);
    const std::span<const double> ref(q_ref_[j].data() + begin, summary.samples);
    const DtwResult r = Dtw(q, ref, band);
    summary.distance[j] = r.distance;
    summary.window = r.window;
  }
  return summary;
}

SessionMetrics MetricsAccumulator::Finish() const {
  SessionMetrics m;
  m.samples = pushed_;
  if (pushed_ == 0) {
    m.dtw_span = options_.dtw_span;
    return m;
  }
  const double n = static_cast<double>(pushed_);
  m.duration_s = last_time_ - first_time_;
  for (std::size_t k = 0; k < kSupportLevels.size(); ++k) {
    m.support_pct[k] = 100.0 * static_cast<double>(support_count_[k]) / n;
    m.cart_table_support_pct[k] = 100.0 * static_cast<double>(cart_table_support_count_[k]) / n;
  }
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    m.tracking_error_rad[j] = abs_error_sum_[j] / n;
  }
  m.dtw = SeriesDtw(0, time_.size(), options_.session_dtw_band_s);
  m.dtw_span = options_.dtw_span;
  if (options_.dtw_span) {
    const auto lo = std::lower_bound(time_.begin(), time_.end(), options_.dtw_span->t0_s);
    const auto hi = std::upper_bound(lo, time_.end(), options_.dtw_span->t1_s);
    m.dtw_span_result =
        SeriesDtw(static_cast<std::size_t>(lo - time_.begin()),
                  static_cast<std::size_t>(hi - time_.begin()), options_.span_dtw_band_s);
  }
  m.imbalance_s = imbalance_s_;
  m.falls = falls_;
  m.abnormal_events = abnormal_events_;
  m.abnormal_ticks = abnormal_ticks_;
  m.corrected_events = corrected_events_;
  m.corrected_ticks = corrected_ticks_;
  m.safety_hold_events = safety_events_;
  m.safety_hold_ticks = safety_ticks_;
  m.above_threshold_events = above_threshold_events_;
  m.above_threshold_s = above_threshold_s_;
  m.peak_force_n = peak_force_;
  m.peak_wearer_force_n = peak_wearer_force_;
  m.force_responses = responses_;
  m.force_responses_dropped = responses_dropped_;
  if (const auto open = force_detector_.OpenEpisode()) {
    if (m.force_responses.size() < options_.max_force_responses) {
      m.force_responses.push_back(*open);
    } else {
      ++m.force_responses_dropped;
    }
  }
  m.distance_m = last_x_ - first_x_;
  m.mean_speed_mps = m.duration_s > 0 ? m.distance_m / m.duration_s : 0;
  m.gait_cycles = gait_cycles_;
  m.series_dropped = pushed_ - time_.size();
  return m;
}

SessionMetrics ComputeMetrics(std::span<const Sample> samples, const MetricsOptions& options) {
  MetricsAccumulator accumulator(samples.size(), options);
  for (const Sample& s : samples) {
    accumulator.Push(s);
  }
  return accumulator.Finish();
}

}  // namespace exo
