#include "ui/session/live_charts.h"

#include <QChart>
#include <QChartView>
#include <QGraphicsLayout>
#include <QGridLayout>
#include <QLineSeries>
#include <QValueAxis>
#include <algorithm>
#include <cmath>

namespace exo::ui {
namespace {

// y range rounded out to `step`, at least `min_span` wide
void fitAxis(QValueAxis* axis, double lo, double hi, double step, double min_span) {
  if (!(lo <= hi)) {
    lo = 0;
    hi = min_span;
  }
  if (hi - lo < min_span) {
    const double mid = 0.5 * (lo + hi);
    lo = mid - 0.5 * min_span;
    hi = mid + 0.5 * min_span;
  }
  axis->setRange(std::floor(lo / step) * step, std::ceil(hi / step) * step);
}

}  // namespace

LiveCharts::LiveCharts(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("liveCharts"));
  auto* grid = new QGridLayout(this);
  grid->setContentsMargins(0, 0, 0, 0);
  grid->setSpacing(2);
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    joints_[j] = makePlot(QString(), tr("measured"), tr("reference"));
  }
  force_ = makePlot(tr("Interaction force |F| (N)"), tr("|F|"), tr("safety threshold"));
  force_.reference->setPen(QPen(QColor(0xc6, 0x28, 0x28), 1.5, Qt::DashLine));
  force_.measured->setPen(QPen(QColor(0x6a, 0x1b, 0x9a), 1.8));
  const Plot* order[] = {&joints_[0], &joints_[1], &force_, &joints_[2], &joints_[3]};
  for (int i = 0; i < 5; ++i) {
    auto* view = new QChartView(order[i]->chart);
    view->setRenderHint(QPainter::Antialiasing, false);
    view->setMinimumSize(220, 140);
    view->setObjectName(QStringLiteral("liveChart%1").arg(i));
    grid->addWidget(view, i / 3, i % 3);
  }
  setAngleUnit(AngleUnit::kDegrees);
}

LiveCharts::Plot LiveCharts::makePlot(const QString& title, const QString& measured,
                                      const QString& reference) {
  Plot p;
  p.chart = new QChart;
  p.chart->setTitle(title);
  QFont titleFont = p.chart->titleFont();
  titleFont.setPointSize(8);
  titleFont.setBold(true);
  p.chart->setTitleFont(titleFont);
  p.chart->setAnimationOptions(QChart::NoAnimation);
  p.chart->legend()->setAlignment(Qt::AlignRight);
  QFont small = p.chart->legend()->font();
  small.setPointSize(7);
  p.chart->legend()->setFont(small);
  p.chart->setMargins(QMargins(0, 0, 0, 0));
  p.chart->layout()->setContentsMargins(0, 0, 0, 0);
  p.chart->setBackgroundRoundness(0);
  p.measured = new QLineSeries;
  p.measured->setName(measured);
  p.measured->setPen(QPen(QColor(0x15, 0x65, 0xc0), 1.8));
  p.reference = new QLineSeries;
  p.reference->setName(reference);
  p.reference->setPen(QPen(QColor(0x90, 0x90, 0x90), 1.2, Qt::DashLine));
  p.chart->addSeries(p.reference);
  p.chart->addSeries(p.measured);
  p.x = new QValueAxis;
  p.x->setLabelFormat(QStringLiteral("%.0f s"));
  p.x->setTickCount(4);
  p.x->setLabelsFont(small);
  p.y = new QValueAxis;
  p.y->setLabelFormat(QStringLiteral("%.0f"));
  p.y->setTickCount(3);
  p.y->setLabelsFont(small);
  p.chart->addAxis(p.x, Qt::AlignBottom);
  p.chart->addAxis(p.y, Qt::AlignLeft);
  for (QLineSeries* s : {p.measured, p.reference}) {
    s->attachAxis(p.x);
    s->attachAxis(p.y);
  }
  p.x->setRange(0, 6);
  p.y->setRange(0, 1);
  return p;
}

void LiveCharts::setForceThreshold(double newtons) { threshold_n_ = newtons; }

void LiveCharts::setAngleUnit(AngleUnit unit) {
  unit_ = unit;
  const QString titles[] = {tr("Right hip flexion (%1)"), tr("Left hip flexion (%1)"),
                            tr("Right knee flexion (%1)"), tr("Left knee flexion (%1)")};
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    joints_[j].chart->setTitle(titles[j].arg(angleSuffix(unit)));
    joints_[j].y->setLabelFormat(unit == AngleUnit::kDegrees ? QStringLiteral("%.0f") : QStringLiteral("%.1f"));
  }
}

void LiveCharts::clear() {
  for (Plot& p : joints_) {
    p.measured->clear();
    p.reference->clear();
  }
  force_.measured->clear();
  force_.reference->clear();
}

void LiveCharts::setSamples(const Sample* samples, std::size_t count, double window_s) {
  if (count == 0) return;
  const double t1 = samples[count - 1].time_s;
  const double t0 = std::max(0.0, t1 - window_s);
  std::size_t first = 0;
  while (first < count && samples[first].time_s < t0) ++first;
  const double x0 = std::max(0.0, t1 - window_s), x1 = std::max(window_s, t1);
  // at most ~300 points per curve: the chart cost stays the same at any control rate
  const std::size_t step = std::max<std::size_t>(1, (count - first) / 300);
  QList<QPointF> q, r;
  q.reserve(static_cast<qsizetype>(count - first));
  r.reserve(static_cast<qsizetype>(count - first));
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    q.clear();
    r.clear();
    const ExoJoint joint = static_cast<ExoJoint>(j);
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = first; i < count; i += step) {
      const double a = displayAngle(ClinicalFlexion(joint, samples[i].q[j]), unit_);
      const double b = displayAngle(ClinicalFlexion(joint, samples[i].q_ref[j]), unit_);
      q.append(QPointF(samples[i].time_s, a));
      r.append(QPointF(samples[i].time_s, b));
      lo = std::min({lo, a, b});
      hi = std::max({hi, a, b});
    }
    Plot& p = joints_[j];
    p.measured->replace(q);
    p.reference->replace(r);
    p.x->setRange(x0, x1);
    const bool deg = unit_ == AngleUnit::kDegrees;
    fitAxis(p.y, lo, hi, deg ? 10 : 0.2, deg ? 40 : 0.7);
  }
  q.clear();
  double hi = threshold_n_;
  for (std::size_t i = first; i < count; ++i) {
    hi = std::max(hi, samples[i].force_n);  // the peak counts even between plotted points
    if ((i - first) % step == 0 || i + 1 == count) q.append(QPointF(samples[i].time_s, samples[i].force_n));
  }
  force_.measured->replace(q);
  force_.reference->replace(QList<QPointF>{QPointF(x0, threshold_n_), QPointF(x1, threshold_n_)});
  force_.x->setRange(x0, x1);
  force_.y->setRange(0, std::max(200.0, std::ceil(hi * 1.1 / 50) * 50));
}

}  // namespace exo::ui
