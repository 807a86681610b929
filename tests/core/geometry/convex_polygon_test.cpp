// ConvexPolygon: hull, membership, signed distance, scaling and the support-domain gauge
// (DESIGN.md "Support polygon", "Support-domain proportions (Table 11)").
#include <QtTest>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "core/geometry/convex_polygon.h"

using exo::ConvexPolygon;
using Eigen::Vector2d;

Q_DECLARE_METATYPE(Vector2d)

namespace {

ConvexPolygon HullOf(const std::vector<Vector2d>& p) { return ConvexPolygon::Hull(p.data(), p.size()); }

// an asymmetric foot-like pentagon, counter-clockwise
const std::vector<Vector2d> kPentagon = {{0.0, 0.0}, {0.26, -0.02}, {0.30, 0.05}, {0.25, 0.12}, {0.02, 0.10}};

bool HasVertex(const ConvexPolygon& poly, const Vector2d& v) {
  for (std::size_t i = 0; i < poly.size(); ++i) {
    if ((poly.vertex(i) - v).norm() < 1e-12) return true;
  }
  return false;
}

// reference distance from p to the polygon's boundary, brute force over the edges
double BoundaryDistance(const std::vector<Vector2d>& v, const Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vector2d a = v[i], b = v[(i + 1) % v.size()];
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p - (a + t * (b - a))).norm());
  }
  return best;
}

// reference inside test by ray casting (independent of the orientation test in the code)
bool RayInside(const std::vector<Vector2d>& v, const Vector2d& p) {
  bool inside = false;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    if ((v[i].y() > p.y()) != (v[j].y() > p.y()) &&
        p.x() < (v[j].x() - v[i].x()) * (p.y() - v[i].y()) / (v[j].y() - v[i].y()) + v[i].x()) {
      inside = !inside;
    }
  }
  return inside;
}

}  // namespace

class ConvexPolygonTest : public QObject {
  Q_OBJECT
 private slots:
  void hullDropsInteriorCollinearAndDuplicatePoints() {
    // unit square with: an interior point, midpoints of two edges (collinear), a repeated corner
    const std::vector<Vector2d> pts = {{0, 0}, {0.5, 0.5}, {1, 0}, {0.5, 0}, {1, 1},
                                       {0, 1}, {1, 1},     {0, 0.5}, {0.25, 0.75}, {0, 0}};
    const ConvexPolygon h = HullOf(pts);
    QCOMPARE(h.size(), std::size_t{4});
    for (const Vector2d& c : {Vector2d(0, 0), Vector2d(1, 0), Vector2d(1, 1), Vector2d(0, 1)}) {
      QVERIFY2(HasVertex(h, c), qPrintable(QString("corner (%1, %2) missing").arg(c.x()).arg(c.y())));
    }
    // counter-clockwise: positive area, every turn is a left turn
    QVERIFY(std::abs(h.Area() - 1.0) < 1e-12);
    for (std::size_t i = 0; i < h.size(); ++i) {
      const Vector2d a = h.vertex(i), b = h.vertex((i + 1) % 4), c = h.vertex((i + 2) % 4);
      const double cross = (b - a).x() * (c - b).y() - (b - a).y() * (c - b).x();
      QVERIFY(cross > 0);
    }
    QVERIFY((h.Centroid() - Vector2d(0.5, 0.5)).norm() < 1e-12);
  }

  void hullOfThePentagonInAnyOrder() {
    std::vector<Vector2d> pts = {kPentagon[3], kPentagon[0], kPentagon[4], kPentagon[1], kPentagon[2],
                                 {0.15, 0.05}, {0.13, -0.01}};  // interior + one on edge 0-1
    const ConvexPolygon h = HullOf(pts);
    QCOMPARE(h.size(), std::size_t{5});
    for (const Vector2d& v : kPentagon) QVERIFY(HasVertex(h, v));
    // shoelace of the known CCW vertex list
    double twice = 0;
    for (std::size_t i = 0; i < kPentagon.size(); ++i) {
      const Vector2d a = kPentagon[i], b = kPentagon[(i + 1) % kPentagon.size()];
      twice += a.x() * b.y() - b.x() * a.y();
    }
    QVERIFY(std::abs(h.Area() - 0.5 * twice) < 1e-12);
  }

  void degenerateHulls() {
    QCOMPARE(ConvexPolygon().size(), std::size_t{0});
    QCOMPARE(HullOf({}).size(), std::size_t{0});
    QCOMPARE(HullOf({{0.3, 0.1}, {0.3, 0.1}, {0.3, 0.1}}).size(), std::size_t{1});
    // collinear points and duplicates collapse to the two end points
    const ConvexPolygon seg = HullOf({{0, 0}, {1, 1}, {0.5, 0.5}, {0, 0}, {0.25, 0.25}, {1, 1}});
    QCOMPARE(seg.size(), std::size_t{2});
    QVERIFY(HasVertex(seg, {0, 0}) && HasVertex(seg, {1, 1}));
    QCOMPARE(seg.Area(), 0.0);
    QVERIFY((seg.Centroid() - Vector2d(0.5, 0.5)).norm() < 1e-12);
    // fewer than three vertices hold nothing, even a point on the segment
    QVERIFY(!seg.Contains({0.5, 0.5}));
    QVERIFY(std::abs(seg.SignedDistance({1, 0}) + std::sqrt(0.5)) < 1e-12);
    QVERIFY(std::abs(HullOf({{0, 0}}).SignedDistance({3, 4}) + 5.0) < 1e-12);
    QVERIFY(std::isinf(ConvexPolygon().SignedDistance({0, 0})) && ConvexPolygon().SignedDistance({0, 0}) < 0);
    QVERIFY(std::isinf(seg.SupportScale({0.5, 0.5}, {0.5, 0.5})));
  }

  void containsAndSignedDistance_data() {
    QTest::addColumn<Vector2d>("p");
    QTest::addColumn<bool>("inside");
    QTest::addColumn<double>("distance");  // signed, + inside
    // unit square
    QTest::newRow("centre") << Vector2d(0.5, 0.5) << true << 0.5;
    QTest::newRow("near bottom edge") << Vector2d(0.5, 0.1) << true << 0.1;
    QTest::newRow("near right edge") << Vector2d(0.97, 0.4) << true << 0.03;
    QTest::newRow("on edge") << Vector2d(1.0, 0.3) << true << 0.0;
    QTest::newRow("on vertex") << Vector2d(0.0, 1.0) << true << 0.0;
    QTest::newRow("just outside edge") << Vector2d(1.0 + 1e-6, 0.3) << false << -1e-6;
    QTest::newRow("outside left") << Vector2d(-0.5, 0.5) << false << -0.5;
    QTest::newRow("outside beyond corner") << Vector2d(2, 2) << false << -std::sqrt(2.0);
    QTest::newRow("outside below") << Vector2d(0.2, -0.25) << false << -0.25;
  }
  void containsAndSignedDistance() {
    QFETCH(Vector2d, p);
    QFETCH(bool, inside);
    QFETCH(double, distance);
    const ConvexPolygon sq = HullOf({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
    QCOMPARE(sq.Contains(p), inside);
    QVERIFY2(std::abs(sq.SignedDistance(p) - distance) < 1e-12,
             qPrintable(QString("SignedDistance %1, expected %2").arg(sq.SignedDistance(p)).arg(distance)));
  }

  void signedDistanceMatchesBruteForceOnThePentagon() {
    const ConvexPolygon h = HullOf(kPentagon);
    int inside = 0, outside = 0;
    for (int i = -10; i <= 40; ++i) {
      for (int j = -8; j <= 20; ++j) {
        const Vector2d p(0.01 * i + 0.0031, 0.01 * j + 0.0017);  // off the lattice of vertices
        const bool in = RayInside(kPentagon, p);
        const double expected = (in ? 1 : -1) * BoundaryDistance(kPentagon, p);
        QVERIFY2(std::abs(h.SignedDistance(p) - expected) < 1e-12,
                 qPrintable(QString("(%1, %2): %3 vs %4").arg(p.x()).arg(p.y()).arg(h.SignedDistance(p)).arg(expected)));
        QCOMPARE(h.Contains(p), in);
        (in ? inside : outside)++;
      }
    }
    QVERIFY(inside > 100 && outside > 100);  // the grid covers both sides
  }

  void scaledAboutACentre() {
    const ConvexPolygon h = HullOf(kPentagon);
    const Vector2d c = h.Centroid();
    for (double f : {0.2, 0.5, 1.0, 2.0}) {
      const ConvexPolygon s = h.Scaled(c, f);
      QCOMPARE(s.size(), h.size());
      for (std::size_t i = 0; i < h.size(); ++i) {
        QVERIFY((s.vertex(i) - (c + f * (h.vertex(i) - c))).norm() < 1e-12);
      }
      QVERIFY(std::abs(s.Area() - f * f * h.Area()) < 1e-12);
      QVERIFY((s.Centroid() - c).norm() < 1e-12);  // scaling about the centroid keeps it
    }
    // about another point: the polygon moves
    const ConvexPolygon off = h.Scaled(Vector2d(0, 0), 0.5);
    QVERIFY((off.Centroid() - 0.5 * c).norm() < 1e-12);
  }

  void supportScaleOnTheSquare() {
    const ConvexPolygon sq = HullOf({{-1, -1}, {1, -1}, {1, 1}, {-1, 1}});
    const Vector2d c(0, 0);
    QCOMPARE(sq.SupportScale(c, c), 0.0);
    QCOMPARE(sq.SupportScale({1, 0.3}, c), 1.0);    // on an edge
    QCOMPARE(sq.SupportScale({1, 1}, c), 1.0);      // on a vertex
    QCOMPARE(sq.SupportScale({2, -0.6}, c), 2.0);   // twice as far as the edge
    QCOMPARE(sq.SupportScale({0.4, -0.1}, c), 0.4);
    QCOMPARE(sq.SupportScale({-0.3, -0.7}, c), 0.7);  // the binding edge is the bottom one
    // a centre off the middle: 0 there, 1 on the boundary, 2 at twice the boundary's distance
    const Vector2d c2(0.5, 0.25);
    QCOMPARE(sq.SupportScale(c2, c2), 0.0);
    QVERIFY(std::abs(sq.SupportScale({1.0, 0.25}, c2) - 1.0) < 1e-12);
    QVERIFY(std::abs(sq.SupportScale({-1.0, 0.25}, c2) - 1.0) < 1e-12);
    QVERIFY(std::abs(sq.SupportScale({1.5, 0.25}, c2) - 2.0) < 1e-12);
    QVERIFY(std::abs(sq.SupportScale({-2.5, 0.25}, c2) - 2.0) < 1e-12);
  }

  // Table 11: "ZMP in the k % support domain" must agree between the gauge and the scaled
  // polygon, including exactly on the scaled boundaries.
  void supportDomainMembership_data() {
    QTest::addColumn<int>("target");  // 0..4: vertex i; 5..9: midpoint of edge i - 5
    QTest::addColumn<double>("s");    // p = c + s (q - c)
    const double fractions[] = {0.0, 0.1, 0.2, 0.39, 0.4, 0.41, 0.6, 0.79, 0.8, 0.99, 1.0, 1.01, 2.0};
    for (int target : {0, 2, 4, 5, 7, 9}) {
      for (double s : fractions) {
        QTest::newRow(qPrintable(QString("%1 %2 s=%3").arg(target < 5 ? "vertex" : "edge").arg(target % 5).arg(s)))
            << target << s;
      }
    }
  }
  void supportDomainMembership() {
    QFETCH(int, target);
    QFETCH(double, s);
    const ConvexPolygon h = HullOf(kPentagon);
    const Vector2d c = h.Centroid();
    const std::size_t n = kPentagon.size();
    const Vector2d q = target < 5 ? kPentagon[target]
                                  : 0.5 * (kPentagon[target - 5] + kPentagon[(target - 4) % n]);
    const Vector2d p = c + s * (q - c);
    const double scale = h.SupportScale(p, c);
    QVERIFY2(std::abs(scale - s) < 1e-9, qPrintable(QString("scale %1, expected %2").arg(scale).arg(s)));
    for (int k : {20, 40, 60, 80, 100}) {
      const double level = k / 100.0;
      const bool expected = s <= level + 1e-12;  // the boundary belongs to the domain
      QVERIFY2(h.Scaled(c, level).Contains(p) == expected,
               qPrintable(QString("k = %1 %%: Contains says %2").arg(k).arg(!expected)));
      QVERIFY2((scale <= level + 1e-9) == expected, qPrintable(QString("k = %1 %%: gauge %2").arg(k).arg(scale)));
    }
  }
};

QTEST_APPLESS_MAIN(ConvexPolygonTest)
#include "convex_polygon_test.moc"
