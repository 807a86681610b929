#pragma once
// Table 11's balance measure on foot pressure (paper §6.2; DESIGN.md "Support domain and Table
// 11: foot pressure"; docs/decisions/table11_foot_pressure.md). One definition for the
// simulation (the model's sole cells) and the hardware (the insole nodes):
//  - the point is the centre of pressure of the sole cells: their positions weighted by load;
//  - the support domain is the convex hull of the sole outlines (all cells of a foot) of the
//    feet that carry at least kSoleLoadShare of the load on both soles: both in double support;
//  - its centre is the hull's area centroid, and the CoP's support scale is its gauge in the
//    domain about that centre (ConvexPolygon::SupportScale): the CoP is inside the k % domain
//    when the scale is <= k / 100.

#include <array>
#include <cstddef>

#include <Eigen/Core>

#include "core/geometry/convex_polygon.h"

namespace exo {

/// Most pressure cells of one sole (the model has 4, an insole node 4..8).
inline constexpr std::size_t kMaxSoleCells = 8;

/// A foot's sole belongs to the support domain when the foot carries at least this share of the
/// load on both soles (5 %; in stance the load on both soles is the body weight, so about 5 % of
/// body weight). A share, not a force: the insoles measure kPa, the model's cells N.
inline constexpr double kSoleLoadShare = 0.05;

/// The pressure cells of one sole at one instant.
struct SoleCells {
  std::size_t count = 0;  ///< cells in use, <= kMaxSoleCells (0: no sole, e.g. an absent insole)
  std::array<Eigen::Vector2d, kMaxSoleCells> position{};  ///< ground plane (world x, y), m
  std::array<double, kMaxSoleCells> load{};  ///< >= 0; any one unit for both soles (N, kPa)
};

/// Index of the feet: [0] right, [1] left.
using SolePair = std::array<SoleCells, 2>;

/// Table 11's quantities of one instant.
struct SoleSupport {
  Eigen::Vector2d cop = Eigen::Vector2d::Zero();     ///< CoP of the cells; (0, 0) if unloaded
  ConvexPolygon domain;                              ///< hull of the loaded feet's outlines
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< domain centroid
  double cop_scale = 0;  ///< SupportScale of the CoP about the centre; +inf without a domain
  std::array<double, 2> foot_load{};     ///< sum of the cell loads [right, left]
  std::array<bool, 2> foot_loaded{};     ///< foot in the domain
  bool loaded = false;                   ///< the soles carry at least min_total_load
};

/// Table 11's CoP and support domain from the sole cells. Negative loads count as 0. With less
/// than `min_total_load` on both soles (airborne; sensor noise) no foot is loaded, the domain is
/// empty and cop_scale is +inf. Pure, never allocates: the control tick calls it.
SoleSupport EstimateSoleSupport(const SolePair& feet, double min_total_load);

}  // namespace exo
