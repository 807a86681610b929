#include "ui/report/report_csv.h"

#include <sstream>

#include "ui/report/csv_text.h"

namespace exo::report {

std::string dtwWindowText(const TrialComparison& c) {
  std::ostringstream s;
  s << "whole session: ";
  if (c.options.session_dtw_band_s) {
    s << "Sakoe-Chiba band " << *c.options.session_dtw_band_s << " s";
    if (c.dtw_window) s << " (" << *c.dtw_window << " samples" << (c.dtw_window_varies ? ", varies" : "") << ")";
  } else {
    s << "full DTW (no band)";
  }
  if (c.options.dtw_span) {
    s << "; span " << c.options.dtw_span->t0_s << "-" << c.options.dtw_span->t1_s << " s: ";
    if (c.options.span_dtw_band_s) {
      s << "band " << *c.options.span_dtw_band_s << " s";
    } else {
      s << "full DTW (no band), as the paper";
    }
  }
  s << "; cost |q - q_ref| (rad) summed along the warping path";
  return s.str();
}

std::string comparisonCsv(const TrialComparison& c, const ReportInfo& info) {
  std::ostringstream out;
  out << "# " << info.title << "\n";
  if (!info.database.empty()) out << "# database: " << info.database << "\n";
  if (!info.generated_at.empty()) out << "# generated: " << info.generated_at << "\n";
  out << "# sessions:";
  for (const TrialResult& t : c.trials) {
    out << " " << t.session_id << " (" << t.controller << ", " << t.status << ")";
  }
  out << "\n# values: mean and sample sd over trials (force_response: over all episodes)\n";
  out << "# DTW: " << dtwWindowText(c) << "\n";
  out << "# table11 support domain k %: ZMP from foot pressure (CoP) inside the hull of the loaded "
         "soles scaled by k/100 about its centroid\n";
  out << "# cart_table_zmp support polygon k %: cart-table ZMP inside the hull of the loaded "
         "contacts scaled by k/100 about its centroid (a balance channel, not Table 11)\n";
  out << "section,metric,unit";
  for (const ControllerSummary& s : c.controllers) {
    out << "," << CsvField(s.controller + " mean") << "," << CsvField(s.controller + " sd") << ","
        << CsvField(s.controller + " n");
  }
  out << "\n";
  auto row = [&](const std::string& section, const std::string& metric, const std::string& unit,
                 auto get) {
    out << section << "," << CsvField(metric) << "," << CsvField(unit);
    for (const ControllerSummary& s : c.controllers) {
      const Stat st = get(s);
      out << "," << CsvNumber(st.mean) << "," << CsvNumber(st.sd) << "," << st.n;
    }
    out << "\n";
  };
  auto count = [](int v, int n) {
    Stat s;
    s.mean = v;
    s.n = n;
    return s;
  };
  for (std::size_t k = 0; k < kSupportLevels.size(); ++k) {
    row("table11", "support_domain_" + std::to_string(kSupportLevels[k]), "%",
        [k](const ControllerSummary& s) { return s.support_pct[k]; });
  }
  for (std::size_t k = 0; k < kSupportLevels.size(); ++k) {
    row("cart_table_zmp", "support_polygon_" + std::to_string(kSupportLevels[k]), "%",
        [k](const ControllerSummary& s) { return s.cart_table_support_pct[k]; });
  }
  std::string span = "dtw_span";
  if (c.options.dtw_span) {
    span += "_" + CsvNumber(c.options.dtw_span->t0_s) + "_" + CsvNumber(c.options.dtw_span->t1_s) + "s";
  }
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    const std::string j(kExoJointKeys[e]);
    row("dtw_session", j, "rad", [e](const ControllerSummary& s) { return s.dtw_rad[e]; });
  }
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    const std::string j(kExoJointKeys[e]);
    row("dtw_session_per_sample", j, "rad",
        [e](const ControllerSummary& s) { return s.dtw_per_sample_rad[e]; });
  }
  if (c.options.dtw_span) {
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      const std::string j(kExoJointKeys[e]);
      row(span, j, "rad", [e](const ControllerSummary& s) { return s.dtw_span_rad[e]; });
    }
  }
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    const std::string j(kExoJointKeys[e]);
    row("tracking_error", j, "rad",
        [e](const ControllerSummary& s) { return s.tracking_error_rad[e]; });
  }
  const std::string below = "time_to_below_" + CsvNumber(c.options.force.threshold_n) + "N";
  row("force_response", "peak", "N", [](const ControllerSummary& s) { return s.response_peak_n; });
  row("force_response", below, "s", [](const ControllerSummary& s) { return s.response_settle_s; });
  row("force_response", "impulse", "N s",
      [](const ControllerSummary& s) { return s.response_impulse_ns; });
  row("force_response", "episodes", "count",
      [&](const ControllerSummary& s) { return count(s.episodes, s.episodes); });
  row("force_response", "settled", "count",
      [&](const ControllerSummary& s) { return count(s.settled_episodes, s.episodes); });
  row("session", "trials", "count", [&](const ControllerSummary& s) {
    return count(static_cast<int>(s.sessions.size()), static_cast<int>(s.sessions.size()));
  });
  row("session", "falls", "count", [&](const ControllerSummary& s) {
    return count(s.falls, static_cast<int>(s.sessions.size()));
  });
  row("session", "duration", "s", [](const ControllerSummary& s) { return s.duration_s; });
  row("session", "distance", "m", [](const ControllerSummary& s) { return s.distance_m; });
  row("session", "imbalance", "%", [](const ControllerSummary& s) { return s.imbalance_pct; });
  row("session", "peak_force", "N",
      [](const ControllerSummary& s) { return s.session_peak_force_n; });
  row("session", "time_above_force_threshold", "s",
      [](const ControllerSummary& s) { return s.session_above_threshold_s; });
  return out.str();
}

}  // namespace exo::report
