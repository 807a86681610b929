#include "ui/session/support_view.h"

#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

namespace exo::ui {
namespace {
constexpr double kSpanM = 0.9;  // ground shown across the smaller side of the widget
}

SupportView::SupportView(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("supportView"));
  setMinimumSize(200, 160);
}

void SupportView::setState(const ConvexPolygon& polygon, QPointF centre, QPointF zmp, QPointF cop,
                           bool inside, std::vector<QPointF> trail) {
  polygon_ = polygon;
  centre_ = centre;
  zmp_ = zmp;
  cop_ = cop;
  inside_ = inside;
  trail_ = std::move(trail);
  update();
}

void SupportView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), Qt::white);
  const double scale = std::min(width(), height()) / kSpanM;  // px per m
  const QPointF mid(width() / 2.0, height() / 2.0);
  auto toScreen = [&](QPointF w) {
    return QPointF(mid.x() + (w.x() - centre_.x()) * scale, mid.y() - (w.y() - centre_.y()) * scale);
  };
  // 10 cm grid
  p.setPen(QPen(QColor(0xe0, 0xe0, 0xe0), 1));
  const double step = 0.1 * scale;
  const double ox = std::fmod(mid.x() - centre_.x() * scale, step);
  const double oy = std::fmod(mid.y() + centre_.y() * scale, step);
  for (double x = ox; x < width(); x += step) p.drawLine(QPointF(x, 0), QPointF(x, height()));
  for (double y = oy; y < height(); y += step) p.drawLine(QPointF(0, y), QPointF(width(), y));

  if (polygon_.size() >= 2) {
    QPolygonF poly;
    for (std::size_t i = 0; i < polygon_.size(); ++i) {
      poly << toScreen(QPointF(polygon_.vertex(i).x(), polygon_.vertex(i).y()));
    }
    p.setPen(QPen(QColor(0x15, 0x65, 0xc0), 2));
    p.setBrush(QColor(0x15, 0x65, 0xc0, 40));
    p.drawPolygon(poly);
  }
  p.setBrush(Qt::NoBrush);
  if (trail_.size() >= 2) {
    QPainterPath path(toScreen(trail_.front()));
    for (std::size_t i = 1; i < trail_.size(); ++i) path.lineTo(toScreen(trail_[i]));
    p.setPen(QPen(QColor(0xc6, 0x28, 0x28, 110), 1.5));
    p.drawPath(path);
  }
  // support centre: a cross
  const QPointF c = toScreen(centre_);
  p.setPen(QPen(QColor(0x15, 0x65, 0xc0), 1.5));
  p.drawLine(c + QPointF(-5, 0), c + QPointF(5, 0));
  p.drawLine(c + QPointF(0, -5), c + QPointF(0, 5));
  // CoP: grey ring; ZMP: filled dot, green inside, red outside
  p.setPen(QPen(QColor(0x55, 0x55, 0x55), 1.5));
  p.drawEllipse(toScreen(cop_), 4, 4);
  p.setPen(Qt::NoPen);
  p.setBrush(inside_ ? QColor(0x2e, 0x7d, 0x32) : QColor(0xc6, 0x28, 0x28));
  p.drawEllipse(toScreen(zmp_), 5.5, 5.5);

  p.setPen(Qt::black);
  p.setBrush(Qt::NoBrush);
  const QString legend = tr("Seen from above (grid 10 cm, walking →)\n● ZMP   ○ CoP   + support centre");
  p.drawText(rect().adjusted(6, 4, -6, -4), Qt::AlignLeft | Qt::AlignTop, legend);
  if (polygon_.size() == 0) {
    p.drawText(rect(), Qt::AlignCenter, tr("no foot on the ground"));
  }
}

}  // namespace exo::ui
