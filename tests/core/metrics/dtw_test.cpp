// DTW against hand-computed cases and against a full-matrix reference implementation.
#include "core/metrics/dtw.h"

#include <QtTest>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

Q_DECLARE_METATYPE(std::vector<double>)
Q_DECLARE_METATYPE(std::optional<std::size_t>)

namespace {

// textbook DTW on the whole (n+1) x (m+1) matrix, band |i - j| <= w
double ReferenceDtw(const std::vector<double>& a, const std::vector<double>& b, std::size_t w) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<double>> d(n + 1, std::vector<double>(m + 1, inf));
  d[0][0] = 0;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      if ((i > j ? i - j : j - i) > w) {
        continue;
      }
      d[i][j] =
          std::abs(a[i - 1] - b[j - 1]) + std::min({d[i - 1][j - 1], d[i - 1][j], d[i][j - 1]});
    }
  }
  return d[n][m];
}

}  // namespace

class DtwTest : public QObject {
  Q_OBJECT

 private slots:
  void handComputed_data() {
    using V = std::vector<double>;
    using B = std::optional<std::size_t>;
    QTest::addColumn<V>("a");
    QTest::addColumn<V>("b");
    QTest::addColumn<B>("band");
    QTest::addColumn<double>("distance");
    QTest::addColumn<B>("window");
    QTest::addColumn<int>("path_length");  // pairs on the optimal path, the shortest on ties
    // identical series cost nothing
    QTest::newRow("identical") << V{1, 2, 3} << V{1, 2, 3} << B{} << 0.0 << B{} << 3;
    QTest::newRow("identical, band 0") << V{1, 2, 3} << V{1, 2, 3} << B{0} << 0.0 << B{0} << 3;
    // b is a delayed by one sample: warping absorbs the shift ...
    QTest::newRow("shifted, full") << V{0, 0, 1, 2, 3} << V{0, 1, 2, 3, 3} << B{} << 0.0 << B{} << 6;
    QTest::newRow("shifted, band 1") << V{0, 0, 1, 2, 3} << V{0, 1, 2, 3, 3} << B{1} << 0.0 << B{1} << 6;
    // ... unless the band forbids it: band 0 is the diagonal, 0+1+1+1+0
    QTest::newRow("shifted, band 0") << V{0, 0, 1, 2, 3} << V{0, 1, 2, 3, 3} << B{0} << 3.0 << B{0} << 5;
    // a peak one sample late: diagonal |5-0| + |0-5| = 10, warped 0
    QTest::newRow("late peak, band 0") << V{0, 5, 0, 0} << V{0, 0, 5, 0} << B{0} << 10.0 << B{0} << 4;
    QTest::newRow("late peak, band 1") << V{0, 5, 0, 0} << V{0, 0, 5, 0} << B{1} << 0.0 << B{1} << 5;
    // unequal lengths: D rows 1,2,3,4 / 1,1,1,1 / 2,2,2,2 -> 2; band 0 widens to |3-4| = 1
    QTest::newRow("unequal, full") << V{1, 2, 3} << V{2, 2, 2, 2} << B{} << 2.0 << B{} << 4;
    QTest::newRow("unequal, band widened") << V{1, 2, 3} << V{2, 2, 2, 2} << B{0} << 2.0 << B{1} << 4;
    // one sample against three: every pair on the path, 2 + 1 + 3
    QTest::newRow("single vs three") << V{3} << V{1, 2, 6} << B{} << 6.0 << B{} << 3;
    QTest::newRow("single vs three, band 0") << V{3} << V{1, 2, 6} << B{0} << 6.0 << B{2} << 3;
    QTest::newRow("both empty") << V{} << V{} << B{} << 0.0 << B{} << 0;
    QTest::newRow("one empty") << V{} << V{1} << B{} << std::numeric_limits<double>::infinity()
                               << B{} << 0;
  }
  void handComputed() {
    QFETCH(std::vector<double>, a);
    QFETCH(std::vector<double>, b);
    QFETCH(std::optional<std::size_t>, band);
    QFETCH(double, distance);
    QFETCH(std::optional<std::size_t>, window);
    QFETCH(int, path_length);
    const exo::DtwResult r = exo::Dtw(a, b, band);
    QCOMPARE(r.distance, distance);
    QCOMPARE(r.window, window);
    QCOMPARE(r.path_length, static_cast<std::size_t>(path_length));
    QCOMPARE(exo::Dtw(b, a, band).path_length, static_cast<std::size_t>(path_length));
    // DTW is symmetric
    QCOMPARE(exo::Dtw(b, a, band).distance, distance);
  }

  void matchesFullMatrixReference() {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> value(-1, 1);
    std::uniform_int_distribution<int> length(1, 40);
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<double> a(length(rng)), b(length(rng));
      for (double& v : a) {
        v = value(rng);
      }
      for (double& v : b) {
        v = value(rng);
      }
      const std::size_t gap = a.size() > b.size() ? a.size() - b.size() : b.size() - a.size();
      const std::size_t band = std::uniform_int_distribution<std::size_t>(0, 12)(rng);
      const double banded = exo::Dtw(a, b, band).distance;
      const double full = exo::Dtw(a, b).distance;
      QVERIFY(std::abs(banded - ReferenceDtw(a, b, std::max(band, gap))) < 1e-12);
      QVERIFY(std::abs(full - ReferenceDtw(a, b, 1000)) < 1e-12);
      QVERIFY(full <= banded + 1e-12);  // a band can only restrict the search
      const std::size_t pairs = exo::Dtw(a, b, band).path_length;
      QVERIFY(pairs >= std::max(a.size(), b.size()) && pairs <= a.size() + b.size() - 1);
    }
  }

  void equalLengthIsAtMostTheDiagonal() {
    // the diagonal is one admissible path: DTW <= sum |a_i - b_i|
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0, 0.1);
    std::vector<double> a(300), b(300);
    double diagonal = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      a[i] = std::sin(0.05 * i);
      b[i] = std::sin(0.05 * i - 0.3) + noise(rng);
      diagonal += std::abs(a[i] - b[i]);
    }
    QVERIFY(exo::Dtw(a, b).distance <= diagonal);
    QCOMPARE(exo::Dtw(a, b, 0).distance, diagonal);
  }
};

QTEST_GUILESS_MAIN(DtwTest)
#include "dtw_test.moc"
