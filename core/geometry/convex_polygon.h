#pragma once
// Planar convex polygons for the support domain (DESIGN.md "Support polygon").

#include <array>
#include <cstddef>

#include <Eigen/Core>

namespace exo {

/// A convex polygon in the ground plane (world x, y, metres), counter-clockwise, at most
/// kMaxVertices vertices. Fixed storage: building and querying it never allocates, so the
/// control tick may use it on any thread.
class ConvexPolygon {
 public:
  static constexpr std::size_t kMaxVertices = 32;

  /// Empty polygon (no support: the body is airborne).
  ConvexPolygon() = default;

  /// Convex hull of `count` points (Andrew's monotone chain). Points beyond kMaxVertices are
  /// ignored. Collinear and duplicate points are dropped. Never allocates.
  static ConvexPolygon Hull(const Eigen::Vector2d* points, std::size_t count);

  /// Number of hull vertices (0 = empty, 1 = point, 2 = segment, >= 3 = area).
  std::size_t size() const { return size_; }
  /// Vertex i, counter-clockwise, i < size().
  const Eigen::Vector2d& vertex(std::size_t i) const { return vertices_[i]; }
  /// Area in m^2 (0 for fewer than three vertices).
  double Area() const;
  /// Area centroid in m; for a point or segment, the mean of its vertices; (0, 0) if empty.
  Eigen::Vector2d Centroid() const;
  /// True when p lies inside or on the boundary (within 1e-9 m). False for fewer than 3 vertices.
  bool Contains(const Eigen::Vector2d& p) const;
  /// Signed distance from p to the boundary in m: positive inside, negative outside.
  /// -infinity for an empty polygon; for a point or segment, minus the distance to it.
  double SignedDistance(const Eigen::Vector2d& p) const;
  /// The polygon scaled by `factor` about `centre` (Table 11's k % support domains).
  ConvexPolygon Scaled(const Eigen::Vector2d& centre, double factor) const;
  /// Smallest factor s >= 0 such that p lies in Scaled(centre, s): 0 at the centre, 1 on the
  /// boundary, > 1 outside; +infinity for fewer than three vertices. `centre` must be inside.
  /// "p is inside the k % support domain" is SupportScale(p, c) <= k / 100.
  double SupportScale(const Eigen::Vector2d& p, const Eigen::Vector2d& centre) const;

 private:
  std::array<Eigen::Vector2d, kMaxVertices> vertices_{};
  std::size_t size_ = 0;
};

}  // namespace exo
