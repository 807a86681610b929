#include "ui/trial/trial_export.h"

#include <QCoreApplication>
#include <QFile>
#include <QFileInfo>
#include <QPageSize>
#include <QPdfWriter>
#include <QTextDocument>
#include <QTextStream>
#include <cmath>
#include <map>
#include <stdexcept>

#include "core/gait/joints.h"
#include "core/metrics/session_metrics.h"

namespace exo::ui {
namespace {

QString tr(const char* text) { return QCoreApplication::translate("exo::ui::TrialReport", text); }

struct Accum {
  std::vector<double> values;
  void add(std::optional<double> v) {
    if (v && std::isfinite(*v)) values.push_back(*v);
  }
  QString text(int decimals, double scale = 1) const {
    if (values.empty()) return QStringLiteral("–");
    double sum = 0;
    for (double v : values) sum += v * scale;
    const double mean = sum / static_cast<double>(values.size());
    double var = 0;
    for (double v : values) var += (v * scale - mean) * (v * scale - mean);
    const double sd = values.size() > 1 ? std::sqrt(var / static_cast<double>(values.size() - 1)) : NAN;
    return formatStat(mean, sd, static_cast<int>(values.size()), decimals);
  }
};

QString csvCell(QString s) {
  if (s.contains(QLatin1Char(',')) || s.contains(QLatin1Char('"')) || s.contains(QLatin1Char('\n'))) {
    s.replace(QStringLiteral("\""), QStringLiteral("\"\""));
    return QLatin1Char('"') + s + QLatin1Char('"');
  }
  return s;
}

}  // namespace

QString formatStat(double mean, double sd, int n, int decimals) {
  if (n <= 0 || !std::isfinite(mean)) return QStringLiteral("–");
  if (n == 1 || !std::isfinite(sd)) return QStringLiteral("%1 (%2)").arg(mean, 0, 'f', decimals).arg(n);
  return QStringLiteral("%1 ± %2 (%3)").arg(mean, 0, 'f', decimals).arg(sd, 0, 'f', decimals).arg(n);
}

ComparisonTable tableFromStoredMetrics(const std::vector<SessionSummary>& sessions, AngleUnit unit) {
  ComparisonTable t;
  std::vector<std::string> order;
  std::map<std::string, std::vector<const SessionSummary*>> by;
  for (const SessionSummary& s : sessions) {
    const std::string& c = s.record.params.controller;
    if (!by.count(c)) order.push_back(c);
    by[c].push_back(&s);
  }
  for (const std::string& c : order) {
    t.controllers << QString::fromStdString(c);
    t.trials.push_back(static_cast<int>(by[c].size()));
  }
  const double angleScale = unit == AngleUnit::kDegrees ? 180.0 / M_PI : 1.0;
  const int angleDecimals = unit == AngleUnit::kDegrees ? 2 : 4;
  auto add = [&](const QString& section, const QString& measure, const QString& u, const std::string& metric,
                 int decimals, double scale) {
    ComparisonTable::Row row{section, measure, u, {}};
    for (const std::string& c : order) {
      Accum a;
      for (const SessionSummary* s : by[c]) a.add(s->metric(metric));
      row.cells.push_back(a.text(decimals, scale));
    }
    t.rows.push_back(row);
  };
  for (int k : kSupportLevels) {
    add(tr("Support domain (Table 11)"), tr("ZMP in the %1 % support domain").arg(k), tr("%"),
        "support_pct_" + std::to_string(k), 1, 1);
  }
  const QString jointNames[] = {tr("right hip"), tr("left hip"), tr("right knee"), tr("left knee")};
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    add(tr("Tracking error (mean |q − q_ref|)"), jointNames[j], angleSuffix(unit),
        "tracking_error_" + std::string(kExoJointKeys[j]), angleDecimals, angleScale);
  }
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    add(tr("DTW, span"), jointNames[j], angleSuffix(unit), "dtw_span_" + std::string(kExoJointKeys[j]),
        angleDecimals, angleScale);
  }
  add(tr("Compliance"), tr("peak |F| per perturbation"), tr("N"), "force_response_peak_mean", 1, 1);
  add(tr("Compliance"), tr("time until |F| < 10 N"), tr("s"), "force_response_settle_mean", 2, 1);
  add(tr("Compliance"), tr("impulse"), tr("N s"), "force_response_impulse_mean", 1, 1);
  add(tr("Session"), tr("falls"), tr("count"), "falls", 0, 1);
  add(tr("Session"), tr("duration"), tr("s"), "duration", 1, 1);
  add(tr("Session"), tr("distance"), tr("m"), "distance", 2, 1);
  add(tr("Session"), tr("time in imbalance"), tr("%"), "imbalance_pct", 1, 1);
  add(tr("Session"), tr("peak interaction force"), tr("N"), "peak_force", 1, 1);
  add(tr("Session"), tr("time above the safety threshold"), tr("s"), "time_above_force_threshold", 2, 1);
  t.notes << tr("Metrics as stored with each session at its end (mean ± sample sd over the "
                "sessions, n in brackets).");
  return t;
}

void writeTablePdf(const ComparisonTable& table, const QString& title, const QStringList& sources,
                   const QString& path) {
  QString html;
  QTextStream out(&html);
  out << "<h2>" << title.toHtmlEscaped() << "</h2>";
  for (const QString& s : sources) out << "<p style='color:#444'>" << s.toHtmlEscaped() << "</p>";
  out << "<table border='1' cellspacing='0' cellpadding='3'><tr><th>" << tr("Section") << "</th><th>"
      << tr("Measure") << "</th><th>" << tr("Unit") << "</th>";
  for (int i = 0; i < table.controllers.size(); ++i) {
    out << "<th>" << table.controllers[i].toHtmlEscaped() << " (" << table.trials[static_cast<std::size_t>(i)]
        << ")</th>";
  }
  out << "</tr>";
  for (const ComparisonTable::Row& r : table.rows) {
    out << "<tr><td>" << r.section.toHtmlEscaped() << "</td><td>" << r.measure.toHtmlEscaped() << "</td><td>"
        << r.unit.toHtmlEscaped() << "</td>";
    for (const QString& c : r.cells) out << "<td align='right'>" << c.toHtmlEscaped() << "</td>";
    out << "</tr>";
  }
  out << "</table>";
  for (const QString& n : table.notes) out << "<p>" << n.toHtmlEscaped() << "</p>";
  {
    QFile probe(path);
    if (!probe.open(QIODevice::WriteOnly | QIODevice::Truncate)) {
      throw std::runtime_error(tr("cannot write %1: %2").arg(path, probe.errorString()).toStdString());
    }
  }
  {
    QPdfWriter writer(path);
    writer.setPageSize(QPageSize(QPageSize::A4));
    writer.setTitle(title);
    writer.setCreator(QStringLiteral("ExoBalance"));
    QTextDocument doc;
    doc.setHtml(html);
    doc.print(&writer);
  }  // the writer completes the file when it goes
  if (QFileInfo(path).size() == 0) {
    throw std::runtime_error(tr("writing %1 produced an empty file").arg(path).toStdString());
  }
}

void writeTableCsv(const ComparisonTable& table, const QString& path) {
  QFile file(path);
  if (!file.open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text)) {
    throw std::runtime_error(tr("cannot write %1: %2").arg(path, file.errorString()).toStdString());
  }
  QTextStream out(&file);
  out << "section,measure,unit";
  for (const QString& c : table.controllers) out << ',' << csvCell(c);
  out << '\n';
  for (const ComparisonTable::Row& r : table.rows) {
    out << csvCell(r.section) << ',' << csvCell(r.measure) << ',' << csvCell(r.unit);
    for (const QString& c : r.cells) out << ',' << csvCell(c);
    out << '\n';
  }
  out.flush();
  if (file.error() != QFileDevice::NoError) {
    throw std::runtime_error(tr("cannot write %1: %2").arg(path, file.errorString()).toStdString());
  }
}

}  // namespace exo::ui
