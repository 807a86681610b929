// DTW against two brute-force references written here, independent of the two-row recurrence of
// core/metrics/dtw.cpp: every warping path enumerated (short series) and the textbook recursion
// D(i, j) = |a_i - b_j| + min(D(i-1, j), D(i, j-1), D(i-1, j-1)) evaluated top-down with a memo
// (longer series). Random series of random lengths, fixed seeds, one data row per setting; with a
// band the result must equal the reference restricted to |i - j| <= w, where w is the band
// widened to |n - m| as dtw.h documents (and reported in DtwResult::window).
//
// Every path sum is accumulated from (0, 0) onwards in both the references and Dtw(), and
// rounding is monotone (x <= y implies fl(x + c) <= fl(y + c)), so the minimum over the paths
// is the same double in all three: the comparisons are exact.
#include <QtTest>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/metrics/dtw.h"

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::size_t Gap(std::size_t x, std::size_t y) { return x > y ? x - y : y - x; }

// depth-first enumeration of every warping path from (0, 0) to (n-1, m-1) with steps (1, 0),
// (0, 1), (1, 1) that stays inside |i - j| <= w; keeps the cheapest sum and counts the paths
class AllPaths {
 public:
  AllPaths(const std::vector<double>& a, const std::vector<double>& b, std::size_t w)
      : a_(a), b_(b), w_(w) {
    Walk(0, 0, 0.0);
  }
  double best() const { return best_; }
  std::int64_t paths() const { return paths_; }

 private:
  void Walk(std::size_t i, std::size_t j, double sum) {
    if (Gap(i, j) > w_) {
      return;
    }
    sum += std::abs(a_[i] - b_[j]);
    if (i + 1 == a_.size() && j + 1 == b_.size()) {
      ++paths_;
      best_ = std::min(best_, sum);
      return;
    }
    if (i + 1 < a_.size()) {
      Walk(i + 1, j, sum);
    }
    if (j + 1 < b_.size()) {
      Walk(i, j + 1, sum);
    }
    if (i + 1 < a_.size() && j + 1 < b_.size()) {
      Walk(i + 1, j + 1, sum);
    }
  }

  const std::vector<double>& a_;
  const std::vector<double>& b_;
  const std::size_t w_;
  double best_ = kInf;
  std::int64_t paths_ = 0;
};

// the recursion top-down, each cell computed once (cells outside the band cost +infinity)
class MemoRecursion {
 public:
  MemoRecursion(const std::vector<double>& a, const std::vector<double>& b, std::size_t w)
      : a_(a), b_(b), w_(w), memo_(a.size() * b.size()), known_(a.size() * b.size(), false) {}

  double Cost(std::size_t i, std::size_t j) {
    if (Gap(i, j) > w_) {
      return kInf;
    }
    const std::size_t k = i * b_.size() + j;
    if (known_[k]) {
      return memo_[k];
    }
    double before = (i == 0 && j == 0) ? 0.0 : kInf;
    if (i > 0) {
      before = std::min(before, Cost(i - 1, j));
    }
    if (j > 0) {
      before = std::min(before, Cost(i, j - 1));
    }
    if (i > 0 && j > 0) {
      before = std::min(before, Cost(i - 1, j - 1));
    }
    known_[k] = true;
    memo_[k] = std::abs(a_[i] - b_[j]) + before;
    return memo_[k];
  }
  double Total() { return Cost(a_.size() - 1, b_.size() - 1); }

 private:
  const std::vector<double>& a_;
  const std::vector<double>& b_;
  const std::size_t w_;
  std::vector<double> memo_;
  std::vector<bool> known_;
};

double Reference(const QString& kind, const std::vector<double>& a, const std::vector<double>& b,
                 std::size_t w) {
  if (kind == QLatin1String("paths")) {
    return AllPaths(a, b, w).best();
  }
  return MemoRecursion(a, b, w).Total();
}

std::string Describe(const std::vector<double>& a, const std::vector<double>& b) {
  std::string s = "n=" + std::to_string(a.size()) + " m=" + std::to_string(b.size()) + " a=[";
  for (double v : a) {
    s += std::to_string(v) + " ";
  }
  s += "] b=[";
  for (double v : b) {
    s += std::to_string(v) + " ";
  }
  return s + "]";
}

}  // namespace

class DtwReferenceTest : public QObject {
  Q_OBJECT

 private slots:
  // the enumeration itself: without a band the number of warping paths from (0, 0) to (p, q) is
  // the Delannoy number D(p, q); with band 0 only the diagonal is left
  void enumerationCountsEveryPath_data() {
    QTest::addColumn<int>("n");
    QTest::addColumn<int>("m");
    QTest::addColumn<int>("band");
    QTest::addColumn<qint64>("paths");
    QTest::newRow("1x1") << 1 << 1 << 10 << qint64{1};
    QTest::newRow("1x5") << 1 << 5 << 10 << qint64{1};
    QTest::newRow("2x2") << 2 << 2 << 10 << qint64{3};      // D(1,1)
    QTest::newRow("3x3") << 3 << 3 << 10 << qint64{13};     // D(2,2)
    QTest::newRow("4x4") << 4 << 4 << 10 << qint64{63};     // D(3,3)
    QTest::newRow("3x5") << 3 << 5 << 10 << qint64{41};     // D(2,4) = 1 + 16 + 24
    QTest::newRow("8x8") << 8 << 8 << 10 << qint64{48639};  // D(7,7)
    QTest::newRow("5x5 band 0") << 5 << 5 << 0 << qint64{1};
    // band 1 on 3x3: the cells off the two outer corners, 13 - 2 paths through (0,2) or (2,0)
    QTest::newRow("3x3 band 1") << 3 << 3 << 1 << qint64{11};
    QTest::newRow("3x5 band 1") << 3 << 5 << 1 << qint64{0};  // |n - m| = 2: no path at all
  }
  void enumerationCountsEveryPath() {
    QFETCH(int, n);
    QFETCH(int, m);
    QFETCH(int, band);
    QFETCH(qint64, paths);
    const std::vector<double> a(n, 0.0), b(m, 0.0);
    QCOMPARE(qint64{AllPaths(a, b, static_cast<std::size_t>(band)).paths()}, paths);
  }

  void matchesBruteForce_data() {
    QTest::addColumn<QString>("reference");  // "paths" (enumeration) or "memo" (recursion)
    QTest::addColumn<int>("seed");
    QTest::addColumn<int>("minLength");
    QTest::addColumn<int>("maxLength");
    QTest::addColumn<bool>("equalLengths");
    QTest::addColumn<int>("band");        // Sakoe-Chiba half-width, -1 for none
    QTest::addColumn<bool>("quantised");  // values on a 1/8 grid (ties between paths)
    QTest::addColumn<int>("trials");
    QTest::addColumn<bool>("widens");  // some trial must have |n - m| > band
    const QString p = QStringLiteral("paths"), r = QStringLiteral("memo");
    QTest::newRow("paths, no band") << p << 1 << 1 << 7 << false << -1 << false << 150 << false;
    QTest::newRow("paths, no band, ties")
        << p << 2 << 1 << 7 << false << -1 << true << 150 << false;
    QTest::newRow("paths, band 0, equal") << p << 3 << 1 << 8 << true << 0 << false << 60 << false;
    QTest::newRow("paths, band 1, equal") << p << 4 << 2 << 8 << true << 1 << false << 60 << false;
    QTest::newRow("paths, band 0, widened")
        << p << 5 << 1 << 7 << false << 0 << false << 150 << true;
    QTest::newRow("paths, band 1") << p << 6 << 1 << 7 << false << 1 << true << 150 << true;
    QTest::newRow("paths, band 2") << p << 7 << 1 << 7 << false << 2 << false << 150 << true;
    QTest::newRow("paths, band 3") << p << 8 << 1 << 7 << false << 3 << false << 150 << true;
    QTest::newRow("memo, no band") << r << 11 << 1 << 80 << false << -1 << false << 100 << false;
    QTest::newRow("memo, no band, equal")
        << r << 12 << 20 << 80 << true << -1 << false << 50 << false;
    QTest::newRow("memo, band 0, equal") << r << 13 << 1 << 80 << true << 0 << false << 50 << false;
    QTest::newRow("memo, band 5, equal, ties")
        << r << 14 << 10 << 80 << true << 5 << true << 50 << false;
    QTest::newRow("memo, band 0, widened")
        << r << 15 << 1 << 80 << false << 0 << false << 100 << true;
    QTest::newRow("memo, band 4") << r << 16 << 1 << 80 << false << 4 << false << 100 << true;
    QTest::newRow("memo, band 10") << r << 17 << 1 << 80 << false << 10 << true << 100 << true;
    QTest::newRow("memo, band 30") << r << 18 << 40 << 80 << false << 30 << false << 100 << true;
    // a band at least as wide as the longer series restricts nothing
    QTest::newRow("memo, band 100") << r << 19 << 1 << 80 << false << 100 << false << 50 << false;
  }
  void matchesBruteForce() {
    QFETCH(QString, reference);
    QFETCH(int, seed);
    QFETCH(int, minLength);
    QFETCH(int, maxLength);
    QFETCH(bool, equalLengths);
    QFETCH(int, band);
    QFETCH(bool, quantised);
    QFETCH(int, trials);
    QFETCH(bool, widens);

    std::mt19937 rng(static_cast<unsigned>(seed));
    std::uniform_int_distribution<int> length(minLength, maxLength);
    std::uniform_real_distribution<double> value(-1.0, 1.0);
    std::uniform_int_distribution<int> grid(-8, 8);
    auto series = [&](int count) {
      std::vector<double> s(static_cast<std::size_t>(count));
      for (double& v : s) {
        v = quantised ? grid(rng) / 8.0 : value(rng);
      }
      return s;
    };
    const std::optional<std::size_t> b_opt =
        band < 0 ? std::nullopt : std::optional<std::size_t>(static_cast<std::size_t>(band));

    int widened = 0;
    for (int trial = 0; trial < trials; ++trial) {
      const int n = length(rng);
      const int m = equalLengths ? n : length(rng);
      const std::vector<double> a = series(n);
      const std::vector<double> b = series(m);
      const std::size_t gap = Gap(a.size(), b.size());
      const std::string what = "trial " + std::to_string(trial) + ": " + Describe(a, b);

      const exo::DtwResult got = exo::Dtw(a, b, b_opt);
      // the window is the band widened to |n - m|, and reported; no band reports none
      const std::optional<std::size_t> window =
          b_opt ? std::optional<std::size_t>(std::max(*b_opt, gap)) : std::nullopt;
      QVERIFY2(got.window == window, what.c_str());
      const std::size_t w = window.value_or(std::max(a.size(), b.size()));

      const double expected = Reference(reference, a, b, w);
      QVERIFY2(std::isfinite(expected), what.c_str());
      QVERIFY2(got.distance == expected, (what + ": Dtw " + std::to_string(got.distance) +
                                          " != reference " + std::to_string(expected))
                                             .c_str());
      // symmetric in its arguments
      QVERIFY2(exo::Dtw(b, a, b_opt).distance == expected, what.c_str());
      if (b_opt) {
        // a band only restricts the search
        QVERIFY2(exo::Dtw(a, b).distance <= got.distance, what.c_str());
        if (*b_opt < gap) {
          // why the band widens: inside the band as given no path reaches (n-1, m-1)
          ++widened;
          QVERIFY2(Reference(reference, a, b, *b_opt) == kInf, what.c_str());
        }
      }
    }
    if (widens) {
      QVERIFY2(widened > 0, "no trial exercised the widened band");
    } else {
      QCOMPARE(widened, 0);
    }
  }

  // the bench's case at a size the recursion still handles: 10 % band, equal lengths
  void tenPercentBandOnSmoothSeries() {
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.05);
    std::vector<double> a(400), b(400);
    for (std::size_t i = 0; i < a.size(); ++i) {
      a[i] = std::sin(0.03 * static_cast<double>(i));
      b[i] = 1.1 * std::sin(0.03 * static_cast<double>(i) - 0.4) + noise(rng);
    }
    const exo::DtwResult got = exo::Dtw(a, b, std::size_t{40});
    QCOMPARE(got.window, std::optional<std::size_t>(40));
    QVERIFY(got.distance == MemoRecursion(a, b, 40).Total());
    // the band binds here: the 0.4 rad lag (~13 samples) fits, a 5-sample band does not
    QVERIFY(exo::Dtw(a, b, std::size_t{5}).distance > got.distance);
  }
};

QTEST_GUILESS_MAIN(DtwReferenceTest)
#include "dtw_reference_test.moc"
