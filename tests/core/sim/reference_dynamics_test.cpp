// AnalyseReferenceDynamics against motions whose balance is known: a pose held still (both ZMPs
// at the CoM, inside the feet), the pose translated sideways (no angular momentum, so the two
// ZMPs agree, and the cart-table ZMP swings beyond the feet for the share computed by hand), and
// the pose rocked about the walking axis (angular momentum about x only, so the ZMPs part
// sideways and not forwards).
#include <QtTest>

#include <cstdio>
#include <fstream>
#include <numbers>

#include "core/sim/reference_dynamics.h"
#include "tests/core/sim/sim_test_support.h"

using namespace exo;

namespace {

// StandingGait's quiet stance, 40 key frames over a 1 s cycle, with `change` applied to key
// frame i at phase i / 40 (the last frame closes the loop).
template <typename Change>
ReferenceGait MovedStance(Change change) {
  const GaitFrame stance = test::StandingGait(test::kQuietStanceLean)->Frames().front();
  std::vector<GaitFrame> frames(41, stance);
  for (int i = 0; i <= 40; ++i) change(frames[i], 2 * std::numbers::pi * (i % 40) / 40.0);
  return ReferenceGait(std::move(frames), 1.0);
}

}  // namespace

class ReferenceDynamicsTest : public QObject {
  Q_OBJECT
 private slots:
  void stillPoseIsBalanced() {
    const ReferenceDynamics r = AnalyseReferenceDynamics(DefaultModelPath(), *test::StandingGait(test::kQuietStanceLean));
    QVERIFY2(r.offset_m.p90 < 1e-6, qPrintable(QString::number(r.offset_m.p90)));
    QCOMPARE(r.cart_table_inside_pct, 100.0);
    QCOMPARE(r.dynamic_inside_pct, 100.0);
    QVERIFY(std::abs(r.mass_kg - 96.0) < 1.0);
  }

  void sidewaysSwayHasNoAngularMomentum() {
    // y = A sin(ωt), A = 5 cm, ω = 2π/s, the feet moving with the body: the cart-table ZMP
    // swings A z_c ω²/g = 16.6 cm about the feet's middle (CoM height z_c = 0.826 m), and
    // their outer sole corners are 12 cm from it, so it is inside for (2/π) asin(12/16.6) =
    // 51.3 % of the cycle
    const ReferenceDynamics r = AnalyseReferenceDynamics(
        DefaultModelPath(), MovedStance([](GaitFrame& f, double angle) { f.root_pos.y() = 0.05 * std::sin(angle); }));
    QVERIFY2(r.offset_m.p90 < 1e-6, qPrintable(QString::number(r.offset_m.p90)));
    QVERIFY2(std::abs(r.cart_table_inside_pct - 51.3) < 1.5, qPrintable(QString::number(r.cart_table_inside_pct)));
    QCOMPARE(r.dynamic_inside_pct, r.cart_table_inside_pct);
  }

  void rockingAboutTheWalkingAxisShiftsTheZmpSideways() {
    const ReferenceDynamics r = AnalyseReferenceDynamics(DefaultModelPath(), MovedStance([](GaitFrame& f, double angle) {
      f.root_quat = Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * std::sin(angle), Eigen::Vector3d::UnitX()));
    }));
    // (the body is not quite symmetric about x: a trace of L_y remains)
    QVERIFY2(r.lateral_m.median > 0.005, qPrintable(QString::number(r.lateral_m.median)));
    QVERIFY2(r.sagittal_m.p90 < 0.01 * r.lateral_m.median, qPrintable(QString::number(r.sagittal_m.p90)));
  }

  void badInputIsNamed() {
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument,
                             AnalyseReferenceDynamics(DefaultModelPath(), *test::WalkingGait(), {.samples = 4}));
    const QString path = QDir::temp().filePath("reference_dynamics_test.xml");
    std::ofstream(path.toStdString()) << "<mujoco><worldbody><body><freejoint/><geom size='0.1'/></body></worldbody></mujoco>";
    try {
      AnalyseReferenceDynamics(path.toStdString(), *test::WalkingGait());
      QFAIL("a model without the 30 joints was accepted");
    } catch (const std::runtime_error& e) {
      QVERIFY2(QString(e.what()).contains("has no joint chest_x"), e.what());
    }
  }
};

QTEST_MAIN(ReferenceDynamicsTest)
#include "reference_dynamics_test.moc"
