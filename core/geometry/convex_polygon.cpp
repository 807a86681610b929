#include "core/geometry/convex_polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace exo {
namespace {

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

}  // namespace

ConvexPolygon ConvexPolygon::Hull(const Eigen::Vector2d* points, std::size_t count) {
  count = std::min(count, kMaxVertices);
  std::array<Eigen::Vector2d, kMaxVertices> p;
  std::copy(points, points + count, p.begin());
  std::sort(p.begin(), p.begin() + count, [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  ConvexPolygon hull;
  if (count == 0) {
    return hull;
  }
  // monotone chain; the scratch holds lower then upper chain (at most 2 * count points)
  std::array<Eigen::Vector2d, 2 * kMaxVertices> h;
  std::size_t k = 0;
  for (std::size_t i = 0; i < count; ++i) {
    while (k >= 2 && Cross(h[k - 2], h[k - 1], p[i]) <= 1e-12) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = count - 1, t = k + 1; i-- > 0;) {
    while (k >= t && Cross(h[k - 2], h[k - 1], p[i]) <= 1e-12) --k;
    h[k++] = p[i];
  }
  std::size_t n = k > 1 ? k - 1 : k;
  // all points identical or collinear collapse to one or two vertices
  if (n == 2 && (h[0] - h[1]).norm() < 1e-12) n = 1;
  hull.size_ = std::min(n, kMaxVertices);
  std::copy(h.begin(), h.begin() + hull.size_, hull.vertices_.begin());
  return hull;
}

double ConvexPolygon::Area() const {
  if (size_ < 3) return 0.0;
  double twice = 0;
  for (std::size_t i = 0; i < size_; ++i) {
    const auto& a = vertices_[i];
    const auto& b = vertices_[(i + 1) % size_];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * twice;
}

Eigen::Vector2d ConvexPolygon::Centroid() const {
  if (size_ == 0) return Eigen::Vector2d::Zero();
  const double area = Area();
  if (size_ < 3 || area <= 1e-14) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < size_; ++i) sum += vertices_[i];
    return sum / static_cast<double>(size_);
  }
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < size_; ++i) {
    const auto& a = vertices_[i];
    const auto& b = vertices_[(i + 1) % size_];
    const double w = a.x() * b.y() - b.x() * a.y();
    c += w * (a + b);
  }
  return c / (6.0 * area);
}

bool ConvexPolygon::Contains(const Eigen::Vector2d& p) const {
  return size_ >= 3 && SignedDistance(p) >= -1e-9;
}

double ConvexPolygon::SignedDistance(const Eigen::Vector2d& p) const {
  if (size_ == 0) return -std::numeric_limits<double>::infinity();
  if (size_ == 1) return -(p - vertices_[0]).norm();
  if (size_ == 2) return -SegmentDistance(p, vertices_[0], vertices_[1]);
  bool inside = true;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < size_; ++i) {
    const auto& a = vertices_[i];
    const auto& b = vertices_[(i + 1) % size_];
    if (Cross(a, b, p) < 0) inside = false;
    nearest = std::min(nearest, SegmentDistance(p, a, b));
  }
  return inside ? nearest : -nearest;
}

ConvexPolygon ConvexPolygon::Scaled(const Eigen::Vector2d& centre, double factor) const {
  ConvexPolygon out = *this;
  for (std::size_t i = 0; i < size_; ++i) {
    out.vertices_[i] = centre + factor * (vertices_[i] - centre);
  }
  return out;
}

double ConvexPolygon::SupportScale(const Eigen::Vector2d& p, const Eigen::Vector2d& centre) const {
  if (size_ < 3) return std::numeric_limits<double>::infinity();
  // gauge function: for each edge line n.x = h (n outward), p is inside the scaled edge when
  // n.(p - c) <= s * (h - n.c); the largest ratio over the edges is the scale
  double scale = 0.0;
  for (std::size_t i = 0; i < size_; ++i) {
    const auto& a = vertices_[i];
    const auto& b = vertices_[(i + 1) % size_];
    const Eigen::Vector2d n(b.y() - a.y(), a.x() - b.x());  // outward for CCW
    const double reach = n.dot(a - centre);
    if (reach <= 1e-15) return std::numeric_limits<double>::infinity();  // centre on an edge
    scale = std::max(scale, n.dot(p - centre) / reach);
  }
  return scale;
}

}  // namespace exo
