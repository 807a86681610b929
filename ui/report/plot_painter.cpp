#include "ui/report/plot_painter.h"

#include <QFontMetricsF>
#include <QPainterPath>
#include <algorithm>
#include <cmath>
#include <limits>

namespace exo::report {
namespace {

QString TickText(double v, double step) {
  if (std::abs(v) < step * 1e-6) v = 0;
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  return QString::number(v, 'f', std::clamp(decimals, 0, 6));
}

QRectF DataRange(const PlotSpec& spec) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const PlotSeries& s : spec.series) {
    for (const QPointF& p : s.points) {
      if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
      x0 = std::min(x0, p.x());
      x1 = std::max(x1, p.x());
      y0 = std::min(y0, p.y());
      y1 = std::max(y1, p.y());
    }
  }
  for (const PlotLine& l : spec.lines) {
    y0 = std::min(y0, l.y);
    y1 = std::max(y1, l.y);
  }
  if (!std::isfinite(x0)) return QRectF(0, 0, 1, 1);
  if (!(x1 > x0)) x1 = x0 + 1;
  if (!(y1 > y0)) {
    y0 -= 0.5;
    y1 += 0.5;
  }
  const double pad = 0.05 * (y1 - y0);
  return QRectF(x0, y0 - pad, x1 - x0, (y1 - y0) + 2 * pad);
}

}  // namespace

std::vector<double> niceTicks(double lo, double hi, int count) {
  std::vector<double> ticks;
  if (!(hi > lo) || count < 1) return ticks;
  const double raw = (hi - lo) / count;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) {
    ticks.push_back(v);
  }
  return ticks;
}

void drawPlot(QPainter& p, const QRectF& area, const PlotSpec& spec) {
  p.save();
  const QFontMetricsF fm(p.font());
  const double line = fm.height();
  // frame of the data area: room for the title, tick labels and axis labels
  QRectF plot(area.left() + 3.6 * line + fm.horizontalAdvance("-0.000"), area.top() + 1.6 * line,
              0, 0);
  plot.setRight(area.right() - 0.5 * line);
  plot.setBottom(area.bottom() - 2.6 * line);
  QRectF r = spec.range ? *spec.range : DataRange(spec);
  if (spec.equal_aspect && plot.width() > 0 && plot.height() > 0) {
    // widen the data range on one axis so that both axes have the same scale
    const double sx = plot.width() / r.width(), sy = plot.height() / r.height();
    if (sx > sy) {
      const double w = plot.width() / sy;
      r = QRectF(r.center().x() - w / 2, r.top(), w, r.height());
    } else {
      const double h = plot.height() / sx;
      r = QRectF(r.left(), r.center().y() - h / 2, r.width(), h);
    }
  }
  auto map = [&](double x, double y) {
    return QPointF(plot.left() + (x - r.left()) / r.width() * plot.width(),
                   plot.bottom() - (y - r.top()) / r.height() * plot.height());
  };

  // title
  QFont bold = p.font();
  bold.setBold(true);
  p.setFont(bold);
  p.setPen(Qt::black);
  p.drawText(QRectF(area.left(), area.top(), area.width(), 1.4 * line),
             Qt::AlignHCenter | Qt::AlignVCenter, spec.title);
  p.setFont(QFont(p.font().family(), p.font().pointSize()));

  // grid and ticks
  const int nx = std::max(2, static_cast<int>(plot.width() / (fm.horizontalAdvance("00000") * 1.6)));
  const int ny = std::max(2, static_cast<int>(plot.height() / (line * 2.2)));
  const std::vector<double> xt = niceTicks(r.left(), r.right(), nx);
  const std::vector<double> yt = niceTicks(r.top(), r.bottom(), ny);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1;
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1;
  p.setPen(QPen(QColor(225, 225, 225), 0.6));
  for (double x : xt) p.drawLine(map(x, r.top()), map(x, r.bottom()));
  for (double y : yt) p.drawLine(map(r.left(), y), map(r.right(), y));
  p.setPen(QPen(Qt::black, 0.8));
  p.drawRect(plot);
  for (double x : xt) {
    const QPointF a = map(x, r.top());
    p.drawLine(a, a + QPointF(0, 3));
    p.drawText(QRectF(a.x() - 40, a.y() + 3, 80, line), Qt::AlignHCenter | Qt::AlignTop,
               TickText(x, xstep));
  }
  for (double y : yt) {
    const QPointF a = map(r.left(), y);
    p.drawLine(a, a - QPointF(3, 0));
    p.drawText(QRectF(area.left(), a.y() - line / 2, a.x() - area.left() - 5, line),
               Qt::AlignRight | Qt::AlignVCenter, TickText(y, ystep));
  }
  p.drawText(QRectF(plot.left(), plot.bottom() + 1.3 * line, plot.width(), line),
             Qt::AlignHCenter | Qt::AlignTop, spec.x_label);
  p.save();
  p.translate(area.left() + 0.2 * line, plot.center().y());
  p.rotate(-90);
  p.drawText(QRectF(-plot.height() / 2, 0, plot.height(), line), Qt::AlignHCenter | Qt::AlignTop,
             spec.y_label);
  p.restore();

  // data, clipped to the frame
  p.setClipRect(plot);
  for (const PlotLine& l : spec.lines) {
    p.setPen(QPen(l.colour, 1.0, l.style));
    p.drawLine(map(r.left(), l.y), map(r.right(), l.y));
  }
  for (const PlotSeries& s : spec.series) {
    if (s.dots) {
      p.setPen(Qt::NoPen);
      p.setBrush(s.colour);
      for (const QPointF& q : s.points) {
        if (std::isfinite(q.x()) && std::isfinite(q.y())) p.drawEllipse(map(q.x(), q.y()), 1.8, 1.8);
      }
      p.setBrush(Qt::NoBrush);
      continue;
    }
    QPainterPath path;
    bool pen_down = false;
    for (const QPointF& q : s.points) {
      if (!std::isfinite(q.x()) || !std::isfinite(q.y())) {
        pen_down = false;
        continue;
      }
      const QPointF d = map(q.x(), q.y());
      if (pen_down) {
        path.lineTo(d);
      } else {
        path.moveTo(d);
        pen_down = true;
      }
    }
    p.setPen(QPen(s.colour, s.width, s.style, Qt::RoundCap, Qt::RoundJoin));
    p.drawPath(path);
  }
  p.setClipping(false);
  for (const PlotLine& l : spec.lines) {
    if (l.label.isEmpty()) continue;
    const QPointF a = map(r.right(), l.y);
    if (a.y() < plot.top() || a.y() > plot.bottom()) continue;
    p.setPen(l.colour);
    p.drawText(QRectF(plot.left(), a.y() - line, plot.width() - 4, line),
               Qt::AlignRight | Qt::AlignBottom, l.label);
  }

  // legend, top left inside the frame
  double y = plot.top() + 4;
  const double swatch = 1.8 * line;
  double legend_w = 0;
  int entries = 0;
  for (const PlotSeries& s : spec.series) {
    if (s.label.isEmpty()) continue;
    legend_w = std::max(legend_w, fm.horizontalAdvance(s.label));
    ++entries;
  }
  if (entries > 0) {
    const QRectF box(plot.left() + 4, y, swatch + legend_w * 1.08 + 18, entries * line + 6);
    p.setPen(QPen(QColor(180, 180, 180), 0.6));
    p.setBrush(QColor(255, 255, 255, 230));
    p.drawRect(box);
    p.setBrush(Qt::NoBrush);
    y += 3;
    for (const PlotSeries& s : spec.series) {
      if (s.label.isEmpty()) continue;
      const double cy = y + line / 2;
      if (s.dots) {
        p.setPen(Qt::NoPen);
        p.setBrush(s.colour);
        p.drawEllipse(QPointF(box.left() + 4 + swatch / 2, cy), 2, 2);
        p.setBrush(Qt::NoBrush);
      } else {
        p.setPen(QPen(s.colour, std::max(1.5, s.width), s.style));
        p.drawLine(QPointF(box.left() + 4, cy), QPointF(box.left() + 4 + swatch, cy));
      }
      p.setPen(Qt::black);
      p.drawText(QRectF(box.left() + 8 + swatch, y, box.right() - box.left() - 10 - swatch, line),
                 Qt::AlignLeft | Qt::AlignVCenter,
                 s.label);
      y += line;
    }
  }
  p.restore();
}

double drawTable(QPainter& p, const QPointF& top_left, const std::vector<double>& widths,
                 const QStringList& header, const std::vector<QStringList>& rows) {
  p.save();
  const QFontMetricsF fm(p.font());
  const double h = fm.height() * 1.35;
  double total_w = 0;
  for (double w : widths) total_w += w;
  auto draw_row = [&](const QStringList& cells, double y, bool head) {
    double x = top_left.x();
    for (int c = 0; c < cells.size() && c < static_cast<int>(widths.size()); ++c) {
      const QRectF cell(x + 4, y, widths[c] - 8, h);
      p.drawText(cell, (c == 0 ? Qt::AlignLeft : Qt::AlignRight) | Qt::AlignVCenter, cells[c]);
      x += widths[c];
    }
    (void)head;
  };
  QFont normal = p.font(), bold = p.font();
  bold.setBold(true);
  double y = top_left.y();
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(235, 240, 248));
  p.drawRect(QRectF(top_left.x(), y, total_w, h));
  p.setBrush(Qt::NoBrush);
  p.setPen(Qt::black);
  p.setFont(bold);
  draw_row(header, y, true);
  p.setFont(normal);
  y += h;
  p.setPen(QPen(Qt::black, 0.8));
  p.drawLine(QPointF(top_left.x(), y), QPointF(top_left.x() + total_w, y));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i % 2 == 1) {
      p.setPen(Qt::NoPen);
      p.setBrush(QColor(248, 248, 248));
      p.drawRect(QRectF(top_left.x(), y, total_w, h));
      p.setBrush(Qt::NoBrush);
    }
    p.setPen(Qt::black);
    draw_row(rows[i], y, false);
    y += h;
  }
  p.setPen(QPen(Qt::black, 0.8));
  p.drawLine(QPointF(top_left.x(), y), QPointF(top_left.x() + total_w, y));
  p.restore();
  return y - top_left.y();
}

}  // namespace exo::report
