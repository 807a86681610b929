#pragma once
// The trial comparison as CSV (issue "Trial reports"): one table, a row per measure and, per
// controller, the columns "<controller> mean", "<controller> sd", "<controller> n". Lines
// starting with '#' before the header say where the numbers come from (database, sessions, DTW
// windows). Sections: table11 (support_domain_20..100, the paper's Table 11 rows, %),
// dtw_session, dtw_session_per_sample, dtw_span, tracking_error (per exo joint, rad),
// force_response (peak N, time_to_below_<threshold>N s, impulse N s, episodes, settled),
// session (trials, falls, duration s, distance m, imbalance %, peak_force N,
// time_above_force_threshold s).

#include <string>

#include "ui/report/trial_comparison.h"

namespace exo::report {

/// Where a report comes from, printed in its header.
struct ReportInfo {
  std::string title = "ExoBalance trial report";
  std::string database;      ///< database file
  std::string generated_at;  ///< ISO-8601 UTC
};

/// The CSV text of `c`.
std::string comparisonCsv(const TrialComparison& c, const ReportInfo& info);
/// The support-domain gauge levels and DTW windows in words, as both writers print them.
std::string dtwWindowText(const TrialComparison& c);

}  // namespace exo::report
