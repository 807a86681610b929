#pragma once
// A static line chart of stored time series (Session review).

#include <QChartView>
#include <QColor>
#include <QPointF>
#include <QString>
#include <vector>

namespace exo::ui {

/// One curve: points in data units (x: session time, s).
struct ChartCurve {
  QString name;
  QColor colour;
  std::vector<QPointF> points;
  Qt::PenStyle style = Qt::SolidLine;
};

/// A chart view showing `curves`; curves with more than `max_points` are thinned (every k-th
/// point, keeping the last) so long sessions draw quickly. `vertical_marks` are session times
/// drawn as thin vertical lines (events). UI thread.
QChartView* makeSeriesChart(const QString& title, const QString& y_title,
                            const std::vector<ChartCurve>& curves,
                            const std::vector<double>& vertical_marks = {},
                            std::size_t max_points = 2000);

}  // namespace exo::ui
