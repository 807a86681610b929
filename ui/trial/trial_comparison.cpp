#include "ui/trial/trial_comparison.h"

#include <QCoreApplication>
#include <QFile>
#include <cmath>
#include <stdexcept>

#include "core/gait/joints.h"
#include "database/audit_log.h"
#include "database/database.h"
#include "ui/common/background_task.h"
#include "ui/common/session_summary.h"
#include "ui/report/report_csv.h"
#include "ui/report/report_pdf.h"
#include "ui/report/trial_comparison.h"
#include "ui/report/trial_loader.h"

namespace exo::ui {
namespace {
QString tr(const char* text, const char* disambiguation = nullptr, int n = -1) {
  return QCoreApplication::translate("exo::ui::TrialReport", text, disambiguation, n);
}
}  // namespace

QString formatStat(double mean, double sd, int n, int decimals) {
  if (n <= 0 || !std::isfinite(mean)) return QStringLiteral("–");
  if (n == 1 || !std::isfinite(sd)) return QStringLiteral("%1 (%2)").arg(mean, 0, 'f', decimals).arg(n);
  return QStringLiteral("%1 ± %2 (%3)").arg(mean, 0, 'f', decimals).arg(sd, 0, 'f', decimals).arg(n);
}

struct TrialReport::Impl {
  std::vector<SessionSummary> sessions;  // stored metrics (the session list)
  report::TrialComparison comparison;
  report::ReportInfo info;
};

TrialReport::~TrialReport() = default;

std::shared_ptr<const TrialReport> TrialReport::build(const std::string& db_file,
                                                      const std::vector<int64_t>& ids,
                                                      TaskControl& control) {
  if (ids.empty()) {
    throw std::invalid_argument(tr("no session is chosen; tick the sessions to compare").toStdString());
  }
  std::shared_ptr<TrialReport> r(new TrialReport);
  r->ids_ = ids;
  r->db_file_ = db_file;
  r->impl_ = std::make_unique<Impl>();
  control.setText(tr("Reading %n session(s)…", nullptr, static_cast<int>(ids.size())));
  control.setProgress(0);
  Database db(db_file);  // this thread's own connection
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (control.cancelled()) return nullptr;
    r->impl_->sessions.push_back(loadSessionSummary(db, ids[i]));
    control.setProgress(0.2 * static_cast<double>(i + 1) / static_cast<double>(ids.size()));
  }
  control.setText(tr("Reading the samples…"));
  std::vector<report::TrialInput> trials = report::loadTrials(db, ids);
  if (control.cancelled()) return nullptr;
  control.setText(tr("Computing the comparison (DTW, support domain, compliance)…"));
  control.setProgress(0.5);
  r->impl_->comparison = report::compareTrials(std::move(trials), MetricsOptions{});
  r->impl_->info.database = db.file_name();
  r->impl_->info.generated_at = UtcTimestamp();
  control.setProgress(1);
  return r;
}

namespace {

ComparisonTable tableFromReport(const report::TrialComparison& c, AngleUnit unit) {
  ComparisonTable t;
  for (const report::ControllerSummary& s : c.controllers) {
    t.controllers << QString::fromStdString(s.controller);
    t.trials.push_back(static_cast<int>(s.sessions.size()));
  }
  const double as = unit == AngleUnit::kDegrees ? 180.0 / M_PI : 1.0;
  const int ad = unit == AngleUnit::kDegrees ? 2 : 4;
  auto row = [&](const QString& section, const QString& measure, const QString& u, auto get, int decimals,
                 double scale) {
    ComparisonTable::Row r{section, measure, u, {}};
    for (const report::ControllerSummary& s : c.controllers) {
      const report::Stat st = get(s);
      r.cells.push_back(formatStat(st.mean * scale, st.sd * scale, st.n, decimals));
    }
    t.rows.push_back(r);
  };
  for (std::size_t k = 0; k < kSupportLevels.size(); ++k) {
    row(tr("Support domain (Table 11)"),
        tr("ZMP from foot pressure (CoP) in the %1 % support domain").arg(kSupportLevels[k]), tr("%"),
        [k](const report::ControllerSummary& s) { return s.support_pct[k]; }, 1, 1);
  }
  for (std::size_t k = 0; k < kSupportLevels.size(); ++k) {
    row(tr("Cart-table ZMP (not Table 11)"),
        tr("cart-table ZMP in the %1 % support polygon").arg(kSupportLevels[k]), tr("%"),
        [k](const report::ControllerSummary& s) { return s.cart_table_support_pct[k]; }, 1, 1);
  }
  const QString joints[] = {tr("right hip"), tr("left hip"), tr("right knee"), tr("left knee")};
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    row(tr("Tracking error (mean |q − q_ref|)"), joints[j], angleSuffix(unit),
        [j](const report::ControllerSummary& s) { return s.tracking_error_rad[j]; }, ad, as);
  }
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    row(tr("DTW, whole session"), joints[j], angleSuffix(unit),
        [j](const report::ControllerSummary& s) { return s.dtw_rad[j]; }, ad, as);
  }
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    row(tr("DTW, span"), joints[j], angleSuffix(unit),
        [j](const report::ControllerSummary& s) { return s.dtw_span_rad[j]; }, ad, as);
  }
  row(tr("Compliance"), tr("peak |F| per perturbation"), tr("N"),
      [](const report::ControllerSummary& s) { return s.response_peak_n; }, 1, 1);
  row(tr("Compliance"), tr("time until |F| < 10 N"), tr("s"),
      [](const report::ControllerSummary& s) { return s.response_settle_s; }, 2, 1);
  row(tr("Compliance"), tr("impulse"), tr("N s"),
      [](const report::ControllerSummary& s) { return s.response_impulse_ns; }, 1, 1);
  row(tr("Session"), tr("duration"), tr("s"), [](const report::ControllerSummary& s) { return s.duration_s; }, 1, 1);
  row(tr("Session"), tr("distance"), tr("m"), [](const report::ControllerSummary& s) { return s.distance_m; }, 2, 1);
  row(tr("Session"), tr("time in imbalance"), tr("%"),
      [](const report::ControllerSummary& s) { return s.imbalance_pct; }, 1, 1);
  row(tr("Session"), tr("peak interaction force"), tr("N"),
      [](const report::ControllerSummary& s) { return s.session_peak_force_n; }, 1, 1);
  row(tr("Session"), tr("time above the safety threshold"), tr("s"),
      [](const report::ControllerSummary& s) { return s.session_above_threshold_s; }, 2, 1);
  ComparisonTable::Row falls{tr("Session"), tr("trials that fell"), tr("count"), {}};
  for (const report::ControllerSummary& s : c.controllers) {
    falls.cells.push_back(QStringLiteral("%1 / %2").arg(s.falls).arg(s.sessions.size()));
  }
  t.rows.push_back(falls);
  t.notes << QString::fromStdString(report::dtwWindowText(c));
  t.notes << tr("Metrics recomputed from the recorded samples (mean ± sample sd over the trials, n in "
                "brackets).");
  return t;
}

}  // namespace

ComparisonTable TrialReport::table(AngleUnit unit) const {
  return tableFromReport(impl_->comparison, unit);
}

void TrialReport::writePdf(const QString& path, AngleUnit unit) const {
  (void)unit;
  report::writeComparisonPdf(impl_->comparison, impl_->info, path);
}

void TrialReport::writeCsv(const QString& path, AngleUnit unit) const {
  (void)unit;
  const std::string text = report::comparisonCsv(impl_->comparison, impl_->info);
  QFile file(path);
  if (!file.open(QIODevice::WriteOnly | QIODevice::Truncate) ||
      file.write(text.data(), static_cast<qint64>(text.size())) != static_cast<qint64>(text.size())) {
    throw std::runtime_error(tr("cannot write %1: %2").arg(path, file.errorString()).toStdString());
  }
}

}  // namespace exo::ui
