// EstimateSoleSupport: Table 11's CoP of the sole cells and the support domain of the loaded
// feet' outlines, on hand-computed cases (DESIGN.md "Support domain and Table 11: foot pressure").
#include <QtTest>

#include <cmath>

#include "core/geometry/sole_support.h"

using exo::EstimateSoleSupport;
using exo::SoleCells;
using exo::SolePair;
using exo::SoleSupport;
using Eigen::Vector2d;

namespace {

// two 0.2 m x 0.1 m soles, 0.1 m apart: right y in [-0.15, -0.05], left y in [0.05, 0.15];
// cells at the corners in the order heel lateral, heel medial, toe lateral, toe medial
SolePair Feet(const std::array<double, 4>& right, const std::array<double, 4>& left) {
  SolePair feet;
  feet[0].count = feet[1].count = 4;
  feet[0].position = {Vector2d(0, -0.15), Vector2d(0, -0.05), Vector2d(0.2, -0.15), Vector2d(0.2, -0.05)};
  feet[1].position = {Vector2d(0, 0.15), Vector2d(0, 0.05), Vector2d(0.2, 0.15), Vector2d(0.2, 0.05)};
  for (std::size_t c = 0; c < 4; ++c) {
    feet[0].load[c] = right[c];
    feet[1].load[c] = left[c];
  }
  return feet;
}

QString Describe(const SoleSupport& s) {
  return QString("cop (%1, %2), centre (%3, %4), scale %5, %6 vertices")
      .arg(s.cop.x()).arg(s.cop.y()).arg(s.centre.x()).arg(s.centre.y()).arg(s.cop_scale)
      .arg(s.domain.size());
}

}  // namespace

class SoleSupportTest : public QObject {
  Q_OBJECT
 private slots:
  void doubleSupportSpansBothSoles() {
    // right heel 100 + 100 N, left 50 N on each cell: total 400 N
    // CoP = ((0.2 * 50 * 2) / 400, (-0.15 * 100 - 0.05 * 100 + 0.15 * 100 + 0.05 * 100) / 400)
    //     = (0.05, 0); domain x in [0, 0.2], y in [-0.15, 0.15], centre (0.1, 0):
    // scale = max(|0.05 - 0.1| / 0.1, 0 / 0.15) = 0.5
    const SoleSupport s = EstimateSoleSupport(Feet({100, 100, 0, 0}, {50, 50, 50, 50}), 5);
    QVERIFY(s.loaded && s.foot_loaded[0] && s.foot_loaded[1]);
    QCOMPARE(s.foot_load[0], 200.0);
    QCOMPARE(s.foot_load[1], 200.0);
    QCOMPARE(s.domain.size(), std::size_t{4});
    QVERIFY2(std::abs(s.domain.Area() - 0.2 * 0.3) < 1e-12, qPrintable(Describe(s)));
    QVERIFY2((s.cop - Vector2d(0.05, 0)).norm() < 1e-12, qPrintable(Describe(s)));
    QVERIFY2((s.centre - Vector2d(0.1, 0)).norm() < 1e-12, qPrintable(Describe(s)));
    QVERIFY2(std::abs(s.cop_scale - 0.5) < 1e-12, qPrintable(Describe(s)));
  }

  void aFootBelowTheShareLeavesTheDomain() {
    // left 2.5 % of 400 N: the domain is the right sole alone (centre (0.1, -0.1), half sizes
    // 0.1 x 0.05); CoP = ((0.2 * 195 + 0.4 * 2.5) / 400, (-0.15 * 195 - 0.05 * 195 + 0.4 * 2.5) / 400)
    //                  = (0.1, -0.095): scale = 0.005 / 0.05 = 0.1
    const SoleSupport s = EstimateSoleSupport(Feet({195, 0, 0, 195}, {2.5, 2.5, 2.5, 2.5}), 5);
    QVERIFY(s.loaded && s.foot_loaded[0] && !s.foot_loaded[1]);
    QVERIFY2(std::abs(s.domain.Area() - 0.2 * 0.1) < 1e-12, qPrintable(Describe(s)));
    QVERIFY2((s.centre - Vector2d(0.1, -0.1)).norm() < 1e-12, qPrintable(Describe(s)));
    QVERIFY2((s.cop - Vector2d(0.1, -0.095)).norm() < 1e-12, qPrintable(Describe(s)));
    QVERIFY2(std::abs(s.cop_scale - 0.1) < 1e-12, qPrintable(Describe(s)));
  }

  void anUnloadedFootCanPullTheCopOutside() {
    // right toe medial 96, left toe medial 4 (4 % < 5 %): CoP = (0.2, (-0.05 * 96 + 0.05 * 4) / 100)
    // = (0.2, -0.046), outside the right sole by 4 mm: scale = 0.054 / 0.05 = 1.08
    SoleSupport s = EstimateSoleSupport(Feet({0, 0, 0, 96}, {0, 0, 0, 4}), 5);
    QVERIFY(!s.foot_loaded[1]);
    QVERIFY2(std::abs(s.cop_scale - 1.08) < 1e-12, qPrintable(Describe(s)));
    QVERIFY(!s.domain.Contains(s.cop));
    // with 6 % on the left heel medial cell the left sole joins the domain (both soles, centre
    // (0.1, 0)): CoP = (0.2 * 0.94, -0.05 * 0.94 + 0.05 * 0.06) = (0.188, -0.044), scale 0.88
    s = EstimateSoleSupport(Feet({0, 0, 0, 94}, {0, 6, 0, 0}), 5);
    QVERIFY(s.foot_loaded[1]);
    QVERIFY2(std::abs(s.cop_scale - 0.88) < 1e-12 && s.domain.Contains(s.cop), qPrintable(Describe(s)));
  }

  void noLoadNoDomain() {
    // 3 N on both soles, below the 5 N asked for: airborne
    const SoleSupport s = EstimateSoleSupport(Feet({1, 1, 0, 0}, {0, 0, 1, 0}), 5);
    QVERIFY(!s.loaded && !s.foot_loaded[0] && !s.foot_loaded[1]);
    QCOMPARE(s.domain.size(), std::size_t{0});
    QVERIFY(std::isinf(s.cop_scale));
    // no cells at all (no insoles) is the same, and negative readings count as 0
    QVERIFY(std::isinf(EstimateSoleSupport(SolePair{}, 0).cop_scale));
    const SoleSupport n = EstimateSoleSupport(Feet({-50, 0, 0, 0}, {0, 0, 0, 0}), 0);
    QVERIFY(!n.loaded && std::isinf(n.cop_scale));
  }
};

QTEST_APPLESS_MAIN(SoleSupportTest)
#include "sole_support_test.moc"
