#pragma once
// SessionMetrics as name/value/unit rows, the form in which the database stores them.

#include <vector>

#include "core/metrics/metric_value.h"
#include "core/metrics/session_metrics.h"

namespace exo {

/// Flattens `m` into rows with stable names (<joint> is a kExoJointKeys entry: right_hip,
/// left_hip, right_knee, left_knee; <k> a kSupportLevels entry; <i> the 1-based episode index):
///
///   samples [count], duration [s], support_pct_<k> [%] (Table 11: the CoP of the sole
///   pressure), cart_table_support_pct_<k> [%] (the cart-table ZMP), tracking_error_<joint> [rad],
///   dtw_<joint> [rad], dtw_band [samples, -1 = full DTW], dtw_samples [count],
///   dtw_span_t0, dtw_span_t1 [s], dtw_span_samples [count], dtw_span_band [samples, -1 = full],
///   dtw_span_<joint> [rad], time_in_imbalance [s], imbalance_pct [% of duration], falls,
///   abnormal_events, abnormal_ticks, corrected_events, corrected_ticks, safety_hold_events,
///   safety_hold_ticks [count], peak_force [N], force_above_threshold_events [count],
///   time_above_force_threshold [s], force_responses, force_responses_unsettled,
///   force_responses_dropped [count], force_response_peak_mean, force_response_peak_max [N],
///   force_response_settle_mean, force_response_settle_max [s, settled episodes],
///   force_response_impulse_mean [N s], force_response_<i>_start [s], force_response_<i>_peak [N],
///   force_response_<i>_settle [s], force_response_<i>_impulse [N s], distance [m],
///   mean_speed [m/s], gait_cycles [count], series_dropped [count].
///
/// Rows whose value is undefined are left out rather than stored as NaN: the dtw_span_* rows
/// without a span (dtw_span_samples stays when a span was asked for), dtw_span_<joint> and
/// dtw_span_band when the span holds no samples, the force_response_* aggregates without
/// episodes (settle ones without a settled episode), force_response_<i>_settle of an unsettled
/// episode. Any thread.
std::vector<MetricValue> ToMetricValues(const SessionMetrics& m);

}  // namespace exo
