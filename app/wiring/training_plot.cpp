#include "app/wiring/training_plot.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <QtGui/QImage>
#include <QtGui/QPainter>
#include <QtGui/QPainterPath>

namespace exo::app {

RewardCurve ReadRewardCurve(const std::string& csv_path, const std::string& label) {
  std::ifstream in(csv_path);
  if (!in) throw std::runtime_error("cannot read training log '" + csv_path + "'");
  std::string header;
  std::getline(in, header);
  std::vector<std::string> names;
  std::stringstream hs(header);
  for (std::string n; std::getline(hs, n, ',');) names.push_back(n);
  const auto col = [&](const std::string& n) {
    const auto it = std::find(names.begin(), names.end(), n);
    if (it == names.end()) throw std::runtime_error("training log '" + csv_path + "' has no column " + n);
    return static_cast<std::size_t>(it - names.begin());
  };
  const std::size_t steps_col = col("total_steps"), return_col = col("mean_episode_return");
  RewardCurve c;
  c.label = label;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string v; std::getline(ls, v, ',');) cells.push_back(v);
    if (cells.size() <= std::max(steps_col, return_col)) continue;
    const double r = std::strtod(cells[return_col].c_str(), nullptr);
    if (!std::isfinite(r)) continue;
    c.steps.push_back(std::strtod(cells[steps_col].c_str(), nullptr));
    c.mean_return.push_back(r);
  }
  return c;
}

void WriteRewardPlot(const std::vector<RewardCurve>& curves, const std::string& png_path,
                     const std::string& title) {
  const int w = 900, h = 500, left = 70, right = 45, top = 40, bottom = 50;
  QImage image(w, h, QImage::Format_RGB32);
  image.fill(Qt::white);
  QPainter p(&image);
  p.setRenderHint(QPainter::Antialiasing);
  double x_max = 1, y_min = 0, y_max = 1;
  for (const RewardCurve& c : curves) {
    for (double s : c.steps) x_max = std::max(x_max, s);
    for (double r : c.mean_return) {
      y_min = std::min(y_min, r);
      y_max = std::max(y_max, r);
    }
  }
  const auto px = [&](double x) { return left + (w - left - right) * x / x_max; };
  const auto py = [&](double y) { return h - bottom - (h - top - bottom) * (y - y_min) / (y_max - y_min); };
  p.setPen(Qt::black);
  p.drawRect(left, top, w - left - right, h - top - bottom);
  p.drawText(QRect(0, 5, w, 30), Qt::AlignCenter, QString::fromStdString(title));
  p.drawText(QRect(left, h - 30, w - left - right, 25), Qt::AlignCenter, "environment steps");
  for (int i = 0; i <= 4; ++i) {
    const double y = y_min + (y_max - y_min) * i / 4, x = x_max * i / 4;
    p.drawText(QRect(0, static_cast<int>(py(y)) - 8, left - 5, 16), Qt::AlignRight, QString::number(y, 'g', 4));
    p.drawText(QRect(static_cast<int>(px(x)) - 40, h - bottom + 2, 80, 16), Qt::AlignCenter, QString::number(x, 'g', 3));
  }
  const QColor colours[] = {QColor(31, 119, 180), QColor(255, 127, 14), QColor(44, 160, 44), QColor(214, 39, 40),
                            QColor(148, 103, 189), QColor(140, 86, 75), QColor(227, 119, 194), QColor(127, 127, 127)};
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const RewardCurve& c = curves[k];
    QPainterPath path;
    for (std::size_t i = 0; i < c.steps.size(); ++i) {
      const QPointF pt(px(c.steps[i]), py(c.mean_return[i]));
      if (i == 0) path.moveTo(pt); else path.lineTo(pt);
    }
    p.setPen(QPen(colours[k % std::size(colours)], 2));
    p.drawPath(path);
    p.drawText(left + 10, top + 20 + 18 * static_cast<int>(k), QString::fromStdString(c.label));
  }
  p.end();
  if (!image.save(QString::fromStdString(png_path), "PNG")) {
    throw std::runtime_error("cannot write plot '" + png_path + "'");
  }
}

}  // namespace exo::app
