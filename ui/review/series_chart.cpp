#include "ui/review/series_chart.h"

#include <QChart>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QValueAxis>
#include <algorithm>
#include <cmath>

namespace exo::ui {

QChartView* makeSeriesChart(const QString& title, const QString& y_title,
                            const std::vector<ChartCurve>& curves,
                            const std::vector<double>& vertical_marks, std::size_t max_points) {
  auto* chart = new QChart;
  chart->setTitle(title);
  chart->setAnimationOptions(QChart::NoAnimation);
  chart->legend()->setAlignment(Qt::AlignBottom);
  chart->setMargins(QMargins(2, 2, 2, 2));
  auto* x = new QValueAxis;
  x->setTitleText(QObject::tr("time (s)"));
  x->setLabelFormat(QStringLiteral("%.1f"));
  auto* y = new QValueAxis;
  y->setTitleText(y_title);
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const ChartCurve& c : curves) {
    const std::size_t step = std::max<std::size_t>(1, (c.points.size() + max_points - 1) / max_points);
    QList<QPointF> pts;
    pts.reserve(static_cast<qsizetype>(c.points.size() / step + 2));
    for (std::size_t i = 0; i < c.points.size(); i += step) pts.append(c.points[i]);
    if (!c.points.empty() && (c.points.size() - 1) % step != 0) pts.append(c.points.back());
    // a non-finite value (e.g. no support polygon while airborne) is a gap: one series per run
    bool first_run = true;
    QList<QPointF> run;
    auto flush = [&] {
      if (run.isEmpty()) return;
      auto* s = new QLineSeries;
      s->setName(c.name);
      s->setPen(QPen(c.colour, 1.6, c.style));
      s->replace(run);
      chart->addSeries(s);
      s->attachAxis(x);
      s->attachAxis(y);
      if (!first_run) chart->legend()->markers(s).value(0)->setVisible(false);
      first_run = false;
      run.clear();
    };
    for (const QPointF& p : pts) {
      if (!std::isfinite(p.y()) || !std::isfinite(p.x())) {
        flush();
        continue;
      }
      x0 = std::min(x0, p.x());
      x1 = std::max(x1, p.x());
      y0 = std::min(y0, p.y());
      y1 = std::max(y1, p.y());
      run.append(p);
    }
    flush();
  }
  if (!(x0 < x1)) {
    x0 = 0;
    x1 = 1;
  }
  if (!(y0 < y1)) {
    y0 = std::isfinite(y0) ? y0 - 1 : 0;
    y1 = std::isfinite(y1) ? y1 + 1 : 1;
  }
  const double pad = 0.05 * (y1 - y0);
  x->setRange(x0, x1);
  y->setRange(y0 - pad, y1 + pad);
  y->applyNiceNumbers();
  x->applyNiceNumbers();
  y0 = y->min() + pad;  // the event marks span the nice range
  y1 = y->max() - pad;
  for (double t : vertical_marks) {
    auto* m = new QLineSeries;
    m->setPen(QPen(QColor(0x6a, 0x1b, 0x9a, 120), 1, Qt::DotLine));
    m->append(t, y0 - pad);
    m->append(t, y1 + pad);
    chart->addSeries(m);
    m->attachAxis(x);
    m->attachAxis(y);
    chart->legend()->markers(m).value(0)->setVisible(false);
  }
  auto* view = new QChartView(chart);
  view->setMinimumSize(380, 220);
  return view;
}

}  // namespace exo::ui
