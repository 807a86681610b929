#pragma once
// The data model of a trial report (issue "Trial reports"; paper §6.2, Table 11, Figure 14):
// stored sessions grouped by controller, each session's metrics recomputed from its samples by
// exo::ComputeMetrics (the same computation as live), summarised as mean ± sd over trials.
// Plain value types, no widgets: the report writers (report_pdf.h, report_csv.h) and the GUI
// read the same structs.

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/metrics/sample.h"
#include "core/metrics/session_metrics.h"

namespace exo::report {

/// Mean ± sample standard deviation (n − 1) of the finite values given; n counts them.
/// n = 0: mean and sd NaN; n = 1: sd NaN.
struct Stat {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double sd = std::numeric_limits<double>::quiet_NaN();
  int n = 0;
};
/// Summarises `values`, skipping non-finite ones.
Stat summarise(const std::vector<double>& values);

/// One stored session, as read from the database (trial_loader.h).
struct TrialInput {
  int64_t session_id = 0;
  std::string controller;
  std::string protocol;  ///< protocol name, "" without a protocol
  std::string patient;   ///< patient code, "" without a patient
  std::string status;    ///< database status ("completed", ...)
  double body_weight_support_pct = 0;
  uint64_t seed = 0;
  bool fell = false;     ///< a fall event was recorded
  std::vector<Sample> samples;
};

/// One trial with its metrics.
struct TrialResult {
  int64_t session_id = 0;
  std::string controller, protocol, patient, status;
  double body_weight_support_pct = 0;
  uint64_t seed = 0;
  bool fell = false;
  /// true when the samples reach the end of the DTW span (shorter trials are left out of the
  /// span DTW: a distance over fewer samples is not comparable)
  bool covers_span = false;
  /// true when the samples carry the CoP's support scale (Table 11 on foot pressure; sessions
  /// recorded before schema 4 do not)
  bool foot_pressure = false;
  SessionMetrics metrics;
  std::vector<Sample> samples;
};

/// The comparison of one controller over its trials.
struct ControllerSummary {
  std::string controller;
  std::vector<int64_t> sessions;  ///< its trials, in input order
  int falls = 0;                  ///< trials that ended with a fall
  Stat duration_s, distance_m, imbalance_pct;
  /// Table 11 rows, %: the CoP of the sole pressure in the loaded soles' domain (trials
  /// recorded before schema 4 have no foot-pressure record and are left out: n counts the rest)
  std::array<Stat, kSupportLevels.size()> support_pct;
  /// the same rows for the cart-table ZMP in the contact polygon (a balance channel), %
  std::array<Stat, kSupportLevels.size()> cart_table_support_pct;
  std::array<Stat, kExoJointCount> tracking_error_rad;  ///< mean |q − q̂|, rad
  std::array<Stat, kExoJointCount> dtw_rad;             ///< whole session, rad
  std::array<Stat, kExoJointCount> dtw_per_sample_rad;  ///< whole session / samples, rad
  std::array<Stat, kExoJointCount> dtw_span_rad;        ///< over the span (covering trials only)
  Stat session_peak_force_n;  ///< max |F| of each trial, N
  /// time of each trial with |F| above the session's safety threshold, s (kSampleForceAboveThreshold;
  /// 0 for older sessions, which had no such flag: docs/decisions/safety-supervisor.md)
  Stat session_above_threshold_s;
  /// Force response over every perturbation episode of the controller's trials (pooled, n =
  /// episodes): peak |F| (N), time from the start until |F| < threshold (s, settled episodes
  /// only), impulse ∫|F| dt (N s).
  Stat response_peak_n, response_settle_s, response_impulse_ns;
  int episodes = 0, settled_episodes = 0;
};

/// A trial report's content.
struct TrialComparison {
  MetricsOptions options;                 ///< span, DTW bands, force threshold used
  std::optional<std::size_t> dtw_window;  ///< whole-session band of the first trial, samples
  bool dtw_window_varies = false;         ///< trials used different bands (different lengths)
  std::vector<TrialResult> trials;        ///< in input order
  /// One per controller: position, admittance, bdmg, optimal first (in that order, those
  /// present), then the others in order of first appearance.
  std::vector<ControllerSummary> controllers;

  /// The trial whose curves the plots show for `controller`: its first trial (nullptr if none).
  const TrialResult* plotTrial(const std::string& controller) const;
};

/// Computes every trial's metrics with `options` and summarises them per controller. Throws
/// std::invalid_argument when `trials` is empty or an option is out of range. Any thread.
TrialComparison compareTrials(std::vector<TrialInput> trials, const MetricsOptions& options);

}  // namespace exo::report
