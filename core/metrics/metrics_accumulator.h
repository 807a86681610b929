#pragma once
// Streaming session metrics, fed by the control loop (DESIGN.md "A session, as data").

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "core/metrics/force_response.h"
#include "core/metrics/sample.h"
#include "core/metrics/session_metrics.h"

namespace exo {

/// Accumulates SessionMetrics one Sample at a time. All storage is reserved by the constructor:
/// Push() never allocates, never throws and is O(1), so the control thread calls it every tick.
/// Running sums (support, tracking, flags, force, distance, cycles) cover every sample pushed.
/// The DTW needs the angle series, kept for at most `capacity` samples: when full, further
/// samples still enter the running sums but not the series; Push returns kSeriesFull and
/// SessionMetrics::series_dropped counts them (the DTW then covers the first `capacity` samples).
/// Not synchronised: one thread pushes; Finish() from that thread or after it stopped pushing.
class MetricsAccumulator {
 public:
  enum class PushStatus { kOk, kSeriesFull };

  /// Series capacity for a session of `duration_s` at `rate_hz` samples per second, with 5 %
  /// and 16 samples of margin for overruns and the final tick.
  static std::size_t CapacityFor(double duration_s, double rate_hz);

  /// Reserves the series for `capacity` samples (9 doubles each) and max_force_responses
  /// episodes. Throws std::invalid_argument naming the option when an option is out of range
  /// (negative band, span with t1 < t0, threshold <= 0).
  explicit MetricsAccumulator(std::size_t capacity, MetricsOptions options = {});

  /// Control thread, every tick, samples in time order. Never allocates or throws.
  PushStatus Push(const Sample& s) noexcept;

  /// The metrics of the samples pushed so far (the accumulator is unchanged, pushing may go on).
  /// Runs the DTWs: allocates, O(n * band) per joint; not for the control tick.
  SessionMetrics Finish() const;

  std::size_t size() const { return pushed_; }
  std::size_t capacity() const { return capacity_; }
  const MetricsOptions& options() const { return options_; }

 private:
  DtwSummary SeriesDtw(std::size_t begin, std::size_t end, std::optional<double> band_s) const;

  MetricsOptions options_;
  std::size_t capacity_;
  std::size_t pushed_ = 0;

  // series for the DTW (struct of arrays: each joint's series is contiguous)
  std::vector<double> time_;
  std::array<std::vector<double>, kExoJointCount> q_;
  std::array<std::vector<double>, kExoJointCount> q_ref_;

  // running sums
  double first_time_ = 0, last_time_ = 0;
  double first_x_ = 0, last_x_ = 0;
  double last_phase_ = 0;
  uint32_t last_flags_ = 0;
  std::array<std::size_t, kSupportLevels.size()> support_count_{};
  std::array<std::size_t, kSupportLevels.size()> cart_table_support_count_{};
  std::array<double, kExoJointCount> abs_error_sum_{};
  double imbalance_s_ = 0;
  int falls_ = 0;
  int abnormal_events_ = 0, abnormal_ticks_ = 0;
  int corrected_events_ = 0, corrected_ticks_ = 0;
  int safety_events_ = 0, safety_ticks_ = 0;
  double peak_force_ = 0;
  double peak_wearer_force_ = 0;
  int above_threshold_events_ = 0;
  double above_threshold_s_ = 0;
  int gait_cycles_ = 0;
  ForceResponseDetector force_detector_;
  std::vector<ForceResponse> responses_;
  std::size_t responses_dropped_ = 0;
};

/// Metrics of a stored session (reports from the database): feeds `samples` through a
/// MetricsAccumulator sized for them, so stored and live metrics are the same computation.
/// Throws what MetricsAccumulator's constructor throws. Any thread.
SessionMetrics ComputeMetrics(std::span<const Sample> samples, const MetricsOptions& options = {});

}  // namespace exo
