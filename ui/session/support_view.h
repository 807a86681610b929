#pragma once
// The ZMP and the support polygon seen from above (live session).

#include <QPointF>
#include <QWidget>
#include <vector>

#include "core/geometry/convex_polygon.h"

namespace exo::ui {

/// Paints the support polygon (loaded foot contacts), its centre, the cart-table ZMP with a
/// short trail, and the CoP, in the ground plane: walking direction (world x) to the right,
/// world y (left) up, a fixed metric scale centred on the support centre. UI thread.
class SupportView : public QWidget {
  Q_OBJECT
 public:
  explicit SupportView(QWidget* parent = nullptr);
  /// The latest state (world x, y in m); `trail` is the ZMP's recent path, oldest first.
  void setState(const ConvexPolygon& polygon, QPointF centre, QPointF zmp, QPointF cop,
                bool inside, std::vector<QPointF> trail);
  QSize sizeHint() const override { return {260, 200}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  ConvexPolygon polygon_;
  QPointF centre_, zmp_, cop_;
  bool inside_ = false;
  std::vector<QPointF> trail_;
};

}  // namespace exo::ui
