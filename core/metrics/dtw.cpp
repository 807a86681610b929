#include "core/metrics/dtw.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace exo {

DtwResult Dtw(std::span<const double> a, std::span<const double> b,
              std::optional<std::size_t> band) {
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  const std::size_t gap = n > m ? n - m : m - n;
  DtwResult result;
  if (band) {
    result.window = std::max(*band, gap);
  }
  if (n == 0 || m == 0) {
    result.distance = (n == 0 && m == 0) ? 0.0 : std::numeric_limits<double>::infinity();
    return result;
  }
  const std::size_t w = result.window.value_or(std::max(n, m));
  constexpr double kInf = std::numeric_limits<double>::infinity();

  // rows of the cumulative cost D[i][j], 1-based j, D[0][0] = 0; row i is valid on [lo_i, hi_i]
  // plus an infinite sentinel on each side, and the band edges only move right as i grows, so
  // row i + 1 reads nothing of row i that was not written (no O(m) reset per row)
  std::vector<double> prev(m + 1, kInf);
  std::vector<double> cur(m + 1, kInf);
  // path length (pairs) of the chosen path to D[i][j]; ties in cost go to the shorter path
  std::vector<std::size_t> prev_len(m + 1, 0);
  std::vector<std::size_t> cur_len(m + 1, 0);
  prev[0] = 0;
  for (std::size_t i = 1; i <= n; ++i) {
    const std::size_t lo = i > w ? i - w : 1;
    const std::size_t hi = std::min(m, i + w);
    cur[lo - 1] = kInf;
    const double ai = a[i - 1];
    for (std::size_t j = lo; j <= hi; ++j) {
      double best = prev[j - 1];
      std::size_t len = prev_len[j - 1];
      const auto consider = [&](double cost, std::size_t length) {
        if (cost < best || (cost == best && length < len)) {
          best = cost;
          len = length;
        }
      };
      consider(prev[j], prev_len[j]);
      consider(cur[j - 1], cur_len[j - 1]);
      cur[j] = std::abs(ai - b[j - 1]) + best;
      cur_len[j] = len + 1;
    }
    if (hi < m) {
      cur[hi + 1] = kInf;
    }
    std::swap(prev, cur);
    std::swap(prev_len, cur_len);
  }
  result.distance = prev[m];
  result.path_length = prev_len[m];
  return result;
}

}  // namespace exo
