#pragma once
// Per-session results (DESIGN.md "Definitions"; paper §5.3 Table 11, §6.2) and the options that
// define them. Plain value types.

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "core/gait/joints.h"
#include "core/metrics/force_response.h"

namespace exo {

/// Table 11's support-domain levels k (%): a sample's CoP is inside the k % domain when
/// Sample::cop_support_scale <= k / 100 (its cart-table ZMP: Sample::zmp_support_scale).
inline constexpr std::array<int, 5> kSupportLevels = {20, 40, 60, 80, 100};
/// A gauge this close above k / 100 is on the scaled domain's edge up to rounding, and counts as
/// inside (as ConvexPolygon::Contains takes its boundary). It matters: a rigid sole resting on
/// an edge puts the CoP of its cells exactly on the domain's boundary, gauge 1 ± 1e-14.
inline constexpr double kSupportScaleTolerance = 1e-9;

/// A closed interval of session time, s.
struct TimeSpan {
  double t0_s = 0;
  double t1_s = 0;
  bool operator==(const TimeSpan&) const = default;
};

/// How a session's metrics are computed. Validated by MetricsAccumulator's constructor.
struct MetricsOptions {
  /// Sakoe-Chiba band of the whole-session DTW, s (converted to samples with the mean sample
  /// period of the session); nullopt: full DTW, O(n^2) — 20 min at 30 Hz is 1.3e9 cells per joint.
  std::optional<double> session_dtw_band_s = 1.0;
  /// Window of the span DTW (Figure 14 uses the paper's 0.6-3.5 s); nullopt: no span DTW.
  std::optional<TimeSpan> dtw_span = TimeSpan{0.6, 3.5};
  /// Band of the span DTW, s; nullopt: full DTW (the paper's comparison).
  std::optional<double> span_dtw_band_s;
  /// Episode detection for the compliance response.
  ForceResponseOptions force;
  /// Episodes kept during the session (storage reserved up front); later ones are counted in
  /// SessionMetrics::force_responses_dropped.
  std::size_t max_force_responses = 256;
};

/// DTW of the measured against the reference angle of each exo joint (q vs q_ref, rad).
struct DtwSummary {
  std::array<double, kExoJointCount> distance{};  ///< indexed by ExoJoint, rad summed on the path
  std::optional<std::size_t> window;              ///< band used, samples; nullopt: full DTW
  std::size_t samples = 0;                        ///< samples in each series compared
  bool operator==(const DtwSummary&) const = default;
};

/// Everything measured over one session. Counts of flags come as "events" (rising edges: a run of
/// consecutive flagged ticks counts once; a flag set on the first sample is an edge) and "ticks"
/// (flagged samples). A sample covers the interval from the previous sample's time to its own,
/// so durations add up to duration_s.
struct SessionMetrics {
  std::size_t samples = 0;
  double duration_s = 0;  ///< last time_s - first time_s
  /// Table 11: share (%) of samples whose CoP of the sole pressure lies in the k % domain of
  /// the loaded soles, k = kSupportLevels[i] (Sample::cop_support_scale; samples without
  /// support, scale +inf or NaN, count as outside).
  std::array<double, kSupportLevels.size()> support_pct{};
  /// The same shares for the cart-table ZMP in the loaded contacts' polygon
  /// (Sample::zmp_support_scale): a balance channel, not Table 11.
  std::array<double, kSupportLevels.size()> cart_table_support_pct{};
  /// Mean |q - q_ref| per exo joint, rad (DESIGN.md "Tracking error").
  std::array<double, kExoJointCount> tracking_error_rad{};
  DtwSummary dtw;                    ///< whole session (samples kept, see series_dropped)
  std::optional<TimeSpan> dtw_span;  ///< the span asked for; nullopt: no span DTW
  DtwSummary dtw_span_result;        ///< samples with t0 <= time_s <= t1
  double imbalance_s = 0;            ///< time with b = 0 (!Sample::balanced())
  int falls = 0;                     ///< kSampleFallen events
  int abnormal_events = 0, abnormal_ticks = 0;        ///< kSampleAbnormal
  int corrected_events = 0, corrected_ticks = 0;      ///< kSampleCorrected
  int safety_hold_events = 0, safety_hold_ticks = 0;  ///< kSampleSafetyHold
  double peak_force_n = 0;                            ///< max Sample::force_n over the session
  /// max Sample::wearer_force_n: the cuffs' share of the wearer's own torque, N
  double peak_wearer_force_n = 0;
  /// kSampleForceAboveThreshold: episodes, and the time they cover, s (a flagged sample stands
  /// for the interval since the previous sample, as for imbalance_s)
  int above_threshold_events = 0;
  double above_threshold_s = 0;
  std::vector<ForceResponse> force_responses;  ///< in time order, the open one last (unsettled)
  std::size_t force_responses_dropped = 0;     ///< episodes beyond max_force_responses
  double distance_m = 0;                       ///< pelvis_x_m last - first (forward progress)
  double mean_speed_mps = 0;                   ///< distance_m / duration_s (0 when duration is 0)
  int gait_cycles = 0;             ///< phase wraps: phase drops by more than 0.5 between samples
  std::size_t series_dropped = 0;  ///< samples beyond the accumulator capacity, absent from DTW

  bool operator==(const SessionMetrics&) const = default;
};

}  // namespace exo
