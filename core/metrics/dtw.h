#pragma once
// Dynamic time warping (DESIGN.md "DTW"; paper §6.2, Figure 14).

#include <cstddef>
#include <optional>
#include <span>

namespace exo {

/// Result of Dtw().
struct DtwResult {
  /// Sum of |a_i - b_j| along the optimal warping path (units of the inputs). It grows with the
  /// number of samples: compare distances computed at the same sample rate.
  double distance = 0;
  /// Sakoe-Chiba half-width actually used, in samples (|i - j| <= window on the path); nullopt
  /// when the full cost matrix was searched (no band).
  std::optional<std::size_t> window;
  /// Number of (i, j) pairs on the optimal warping path, max(n, m) <= path_length <= n + m - 1;
  /// 0 when either series is empty. Among paths of equal cost the shortest is taken, so the
  /// figure is well defined (equal series give n).
  std::size_t path_length = 0;

  bool operator==(const DtwResult&) const = default;
};

/// Classic DTW between a (n samples) and b (m samples) with cost |a_i - b_j|, steps (1,0), (0,1),
/// (1,1), path from (0,0) to (n-1,m-1). `band`: Sakoe-Chiba window in samples, nullopt for none;
/// it is widened to |n - m| when smaller, since no path could end otherwise (the result reports the
/// window used). Both empty: 0; exactly one empty: +infinity. O(n*min(m, 2w+1)) time, O(m) memory
/// (two rows of cost, two of path length). Allocates the rows: not for the control tick. Any thread.
DtwResult Dtw(std::span<const double> a, std::span<const double> b,
              std::optional<std::size_t> band = std::nullopt);

}  // namespace exo
