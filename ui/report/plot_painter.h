#pragma once
// Line plots and tables drawn with QPainter (for the PDF report; any QPaintDevice works).
// Needs a QGuiApplication (fonts). Calls come from the thread that owns the painter.

#include <QColor>
#include <QPainter>
#include <QPointF>
#include <QRectF>
#include <QString>
#include <QStringList>
#include <optional>
#include <vector>

namespace exo::report {

/// One curve of a plot (data coordinates).
struct PlotSeries {
  QString label;  ///< legend entry; empty: not in the legend
  QColor colour;
  std::vector<QPointF> points;
  Qt::PenStyle style = Qt::SolidLine;
  double width = 1.2;    ///< pen width, px
  bool dots = false;     ///< draw points instead of a line
  /// a point with a non-finite coordinate breaks the line (gaps)
};

/// A horizontal reference line (a threshold) with a label at its right end.
struct PlotLine {
  double y = 0;
  QString label;
  QColor colour = Qt::red;
  Qt::PenStyle style = Qt::DashLine;
};

/// A plot: axes with ticks, grid, curves, reference lines and a legend.
struct PlotSpec {
  QString title, x_label, y_label;
  std::vector<PlotSeries> series;
  std::vector<PlotLine> lines;
  std::optional<QRectF> range;  ///< data range (x, y, w, h); else from the data and lines
  bool equal_aspect = false;    ///< one data unit is as long on both axes
};

/// Draws `spec` inside `area` (device coordinates).
void drawPlot(QPainter& painter, const QRectF& area, const PlotSpec& spec);

/// Draws a table with a bold header row at `top_left`; returns its height. `widths` are the
/// column widths in device units; cells are left-aligned in the first column, right-aligned
/// elsewhere.
double drawTable(QPainter& painter, const QPointF& top_left, const std::vector<double>& widths,
                 const QStringList& header, const std::vector<QStringList>& rows);

/// "Nice" tick positions (1, 2, 5 × 10^k steps) covering [lo, hi], about `count` of them.
std::vector<double> niceTicks(double lo, double hi, int count);

}  // namespace exo::report
