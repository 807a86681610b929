#include "ui/report/patient_progress.h"

#include <QCoreApplication>
#include <QDateTime>
#include <QFont>
#include <QPageLayout>
#include <QPageSize>
#include <QPdfWriter>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/metrics/force_response.h"
#include "database/metric_repository.h"
#include "database/patient_repository.h"
#include "database/protocol_repository.h"
#include "database/session_repository.h"
#include "ui/report/csv_text.h"
#include "ui/report/report_pdf.h"

namespace exo::report {
namespace {

QString Tr(const char* text) { return QCoreApplication::translate("PatientProgress", text); }

QString Q(const std::string& s) { return QString::fromStdString(s); }

double Days(const std::string& iso, const std::string& first) {
  const QDateTime t = QDateTime::fromString(Q(iso), Qt::ISODateWithMs);
  const QDateTime t0 = QDateTime::fromString(Q(first), Qt::ISODateWithMs);
  if (!t.isValid() || !t0.isValid()) return 0;
  return static_cast<double>(t0.msecsTo(t)) / 86'400'000.0;
}

}  // namespace

const std::vector<ProgressMeasure>& progressMeasures() {
  // the stored metrics' names (core/metrics/metric_values.h); time to below f_min is the mean
  // over the session's settled force-response episodes, as the trial report's
  static const std::vector<ProgressMeasure> measures = {
      {"support_pct_100", Tr("Table 11: CoP in the 100 % domain"), "%"},
      {"support_pct_40", Tr("Table 11: CoP in the 40 % domain"), "%"},
      {"dtw_right_hip", Tr("DTW right hip"), "rad"},
      {"dtw_left_hip", Tr("DTW left hip"), "rad"},
      {"dtw_right_knee", Tr("DTW right knee"), "rad"},
      {"dtw_left_knee", Tr("DTW left knee"), "rad"},
      {"peak_force", Tr("Peak interaction force"), "N"},
      {"force_response_settle_mean",
       Tr("Time to below %1 N").arg(ForceResponseOptions{}.threshold_n), "s"},
      {"distance", Tr("Distance walked"), "m"},
      {"mean_speed", Tr("Mean speed"), "m/s"},
      {"falls", Tr("Falls"), "count"},
  };
  return measures;
}

PatientProgress loadPatientProgress(const Database& db, int64_t patient_id) {
  PatientProgress out;
  const Patient patient = PatientRepository(db).Get(patient_id);
  out.patient_code = patient.code;
  ProtocolRepository protocols(db);
  MetricRepository metrics(db);
  const auto& measures = progressMeasures();
  for (const SessionRecord& s : SessionRepository(db).ListByPatient(patient_id)) {
    if (s.status == SessionStatus::kPlanned || s.status == SessionStatus::kRunning) continue;
    const std::vector<MetricValue> stored = metrics.Read(s.id);
    if (stored.empty()) continue;  // interrupted before its metrics were stored
    ProgressPoint p;
    p.session_id = s.id;
    p.date = s.started_at.empty() ? s.planned_at : s.started_at;
    p.controller = s.params.controller;
    p.status = std::string(SessionStatusName(s.status));
    if (s.protocol_id) {
      if (auto r = protocols.Find(*s.protocol_id)) p.protocol = r->name;
    }
    p.values.assign(measures.size(), std::numeric_limits<double>::quiet_NaN());
    for (const MetricValue& m : stored) {
      for (std::size_t i = 0; i < measures.size(); ++i) {
        if (measures[i].metric == m.name) p.values[i] = m.value;
      }
    }
    out.points.push_back(std::move(p));
  }
  std::stable_sort(out.points.begin(), out.points.end(),
                   [](const ProgressPoint& a, const ProgressPoint& b) { return a.date < b.date; });
  for (ProgressPoint& p : out.points) {
    p.days = Days(p.date, out.points.front().date);
    if (std::find(out.controllers.begin(), out.controllers.end(), p.controller) ==
        out.controllers.end()) {
      out.controllers.push_back(p.controller);
    }
  }
  return out;
}

PlotSpec progressPlot(const PatientProgress& progress, std::size_t index) {
  const ProgressMeasure& m = progressMeasures().at(index);
  PlotSpec spec;
  spec.title = m.title;
  spec.x_label = Tr("days since the first session");
  spec.y_label = m.unit;
  for (std::size_t c = 0; c < progress.controllers.size(); ++c) {
    const std::string& name = progress.controllers[c];
    PlotSeries line, dots;
    line.colour = dots.colour = controllerColour(name, static_cast<int>(c));
    line.width = 0.6;
    dots.label = Q(name);
    dots.dots = true;
    dots.width = 3.5;
    for (const ProgressPoint& p : progress.points) {
      if (p.controller != name || !std::isfinite(p.values[index])) continue;
      line.points.emplace_back(p.days, p.values[index]);
      dots.points.emplace_back(p.days, p.values[index]);
    }
    spec.series.push_back(std::move(line));
    spec.series.push_back(std::move(dots));
  }
  return spec;
}

void drawProgressPlots(QPainter& painter, const QRectF& area, const PatientProgress& progress,
                       int columns) {
  const std::size_t n = progressMeasures().size();
  const int cols = std::max(1, columns);
  const int rows = static_cast<int>((n + cols - 1) / cols);
  const double w = area.width() / cols, h = area.height() / rows;
  for (std::size_t i = 0; i < n; ++i) {
    const int r = static_cast<int>(i) / cols, c = static_cast<int>(i) % cols;
    const QRectF cell(area.left() + c * w, area.top() + r * h, w, h);
    drawPlot(painter, cell.adjusted(4, 4, -4, -4), progressPlot(progress, i));
  }
}

std::string progressCsv(const PatientProgress& progress) {
  std::ostringstream out;
  const auto& measures = progressMeasures();
  out << "# ExoBalance patient progress: " << progress.patient_code << "\n";
  out << "# one row per session by date; values are the session's stored metrics:";
  for (const ProgressMeasure& m : measures) {
    out << " " << m.metric << " [" << m.unit.toStdString() << "]";
  }
  out << "\nsession,date,days,controller,status,protocol";
  for (const ProgressMeasure& m : measures) out << "," << m.metric;
  out << "\n";
  for (const ProgressPoint& p : progress.points) {
    out << p.session_id << "," << CsvField(p.date) << "," << CsvNumber(p.days) << "," << CsvField(p.controller)
        << "," << p.status << "," << CsvField(p.protocol);
    for (double v : p.values) out << "," << CsvNumber(v);
    out << "\n";
  }
  return out.str();
}

void writeProgressPdf(const PatientProgress& progress, const QString& path) {
  if (progress.points.empty()) {
    throw std::runtime_error("patient " + progress.patient_code +
                             " has no session with stored metrics to show");
  }
  QPdfWriter writer(path);
  writer.setPageSize(QPageSize(QPageSize::A4));
  writer.setPageMargins(QMarginsF(14, 14, 14, 14), QPageLayout::Millimeter);
  writer.setResolution(100);
  writer.setTitle(Tr("Progress of %1").arg(Q(progress.patient_code)));
  writer.setCreator(QStringLiteral("ExoBalance"));
  QPainter p;
  if (!p.begin(&writer)) {
    throw std::runtime_error("cannot write the PDF '" + path.toStdString() + "'");
  }
  p.setRenderHint(QPainter::Antialiasing);
  QFont font(QStringLiteral("DejaVu Sans"));
  font.setPointSizeF(7.5);
  p.setFont(font);
  const double w = writer.width(), h = writer.height();
  QFont title = font;
  title.setBold(true);
  title.setPointSizeF(11);
  p.setFont(title);
  p.drawText(QRectF(0, 0, w, 24), Qt::AlignLeft | Qt::AlignVCenter,
             Tr("Progress of patient %1: %2 session(s), %3 to %4")
                 .arg(Q(progress.patient_code))
                 .arg(progress.points.size())
                 .arg(Q(progress.points.front().date.substr(0, 10)),
                      Q(progress.points.back().date.substr(0, 10))));
  p.setFont(font);
  drawProgressPlots(p, QRectF(0, 30, w, h - 30), progress, 3);

  writer.newPage();
  QStringList header{Tr("session"), Tr("date"), Tr("controller"), Tr("status")};
  std::vector<double> widths{40, 95, 55, 45};
  for (const ProgressMeasure& m : progressMeasures()) {
    header << Q(m.metric).replace(QStringLiteral("_"), QStringLiteral(" ")) + "\n" + m.unit;
    widths.push_back((w - 235) / static_cast<double>(progressMeasures().size()));
  }
  std::vector<QStringList> rows;
  for (const ProgressPoint& pt : progress.points) {
    QStringList row{QString::number(pt.session_id), Q(pt.date.substr(0, 16)).replace('T', ' '),
                    Q(pt.controller), Q(pt.status)};
    for (double v : pt.values) row << (std::isfinite(v) ? QString::number(v, 'g', 4) : QString());
    rows.push_back(row);
  }
  drawTable(p, QPointF(0, 0), widths, header, rows);
  if (!p.end()) throw std::runtime_error("writing the PDF '" + path.toStdString() + "' failed");
}

}  // namespace exo::report
