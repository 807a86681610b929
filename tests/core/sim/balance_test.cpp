// BalanceEstimator (core/sim/balance.h): cart-table ZMP, CoP, support polygon, b and its
// debounce, on inline MJCF and on the shipped model (DESIGN.md "ZMP — the physics trap first").
#include <QtTest>

#include <cmath>
#include <string>

#include "core/sim/balance.h"
#include "core/sim/exo_simulation.h"
#include "core/sim/mujoco_handles.h"
#include "core/sim/protocol.h"
#include "tests/core/sim/sim_test_support.h"

using namespace exo;

namespace {

// a 10 kg, 0.2 m cube resting with its centre at (0.3, 0.2)
constexpr char kRestingBox[] = R"(
<mujoco>
  <option timestep="0.002"/>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1"/>
    <body name="box" pos="0.3 0.2 0.1">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.1" mass="10"/>
    </body>
  </worldbody>
</mujoco>)";

// a 10 kg column 0.1 x 0.1 x 0.5 m standing at (0.3, 0.2)
constexpr char kColumn[] = R"(
<mujoco>
  <option timestep="0.002"/>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1"/>
    <body name="column" pos="0.3 0.2 0.25">
      <freejoint/>
      <geom type="box" size="0.05 0.05 0.25" mass="10"/>
    </body>
  </worldbody>
</mujoco>)";

// an inverted pendulum on a flat foot: a 40 kg mass on a passive ankle hinge above a 4 kg
// sole plate 0.24 x 0.12 m; the sole stays flat while the pendulum falls (a humanoid falling
// about its ankles)
constexpr char kPendulumOnFoot[] = R"(
<mujoco>
  <option timestep="0.002"/>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1"/>
    <body name="foot" pos="0 0 0.02">
      <freejoint/>
      <geom type="box" size="0.12 0.06 0.02" mass="4"/>
      <body name="pendulum" pos="0 0 0.02">
        <joint name="ankle" type="hinge" axis="0 1 0"/>
        <geom name="leg" type="capsule" fromto="0 0 0.05 0 0 0.8" size="0.03" mass="2"/>
        <geom name="mass" type="sphere" pos="0 0 0.85" size="0.1" mass="40"/>
      </body>
    </body>
  </worldbody>
</mujoco>)";

// a 20 kg plank 0.2 x 0.4 m whose corners are sole cells: the right sole's cells at y = -0.2
// (lateral, where the plank's corners touch) and -0.1 (medial, unloaded), the left's at +0.2 and
// +0.1. A 10 kg mass 5 cm forward of the plank's centre puts the CoM at x = 0.325.
constexpr char kPlankOnSoleCells[] = R"(
<mujoco>
  <option timestep="0.002"/>
  <default><site type="box" size="0.02 0.02 0.01"/></default>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1"/>
    <body name="plank" pos="0.3 0.2 0.02">
      <freejoint/>
      <geom type="box" size="0.1 0.2 0.02" mass="10"/>
      <geom type="sphere" pos="0.05 0 0.05" size="0.03" mass="10" contype="0" conaffinity="0"/>
      <site name="right_heel_lateral" pos="-0.1 -0.2 -0.02"/>
      <site name="right_heel_medial" pos="-0.1 -0.1 -0.02"/>
      <site name="right_toe_lateral" pos="0.1 -0.2 -0.02"/>
      <site name="right_toe_medial" pos="0.1 -0.1 -0.02"/>
      <site name="left_heel_lateral" pos="-0.1 0.2 -0.02"/>
      <site name="left_heel_medial" pos="-0.1 0.1 -0.02"/>
      <site name="left_toe_lateral" pos="0.1 0.2 -0.02"/>
      <site name="left_toe_medial" pos="0.1 0.1 -0.02"/>
    </body>
  </worldbody>
  <sensor>
    <touch site="right_heel_lateral"/> <touch site="right_heel_medial"/>
    <touch site="right_toe_lateral"/> <touch site="right_toe_medial"/>
    <touch site="left_heel_lateral"/> <touch site="left_heel_medial"/>
    <touch site="left_toe_lateral"/> <touch site="left_toe_medial"/>
  </sensor>
</mujoco>)";

struct Scene {
  MjModelPtr m;
  MjDataPtr d;
  explicit Scene(const char* xml) : m(LoadModelFromString(xml)), d(MakeData(m.get())) {}
  void Step(int n) {
    for (int i = 0; i < n; ++i) mj_step(m.get(), d.get());
  }
};

// distance of p from the polygon, >= 0 outside (0 inside or on it)
double Outside(const ConvexPolygon& poly, const Eigen::Vector2d& p) {
  return std::max(0.0, -poly.SignedDistance(p));
}

}  // namespace

class BalanceTest : public QObject {
  Q_OBJECT
 private slots:
  void restingBoxZmpEqualsCopAtItsCentre() {
    Scene s(kRestingBox);
    s.Step(500);  // 1 s to settle
    BalanceEstimator est(s.m.get());
    const BalanceState& b = est.Update(s.m.get(), s.d.get(), Eigen::Vector3d::Zero());
    const Eigen::Vector2d centre(0.3, 0.2);
    QVERIFY2((b.zmp - b.cop).norm() < 1e-3, qPrintable(QString("|zmp - cop| = %1").arg((b.zmp - b.cop).norm())));
    QVERIFY2((b.zmp - centre).norm() < 1e-3, qPrintable(QString("zmp (%1, %2)").arg(b.zmp.x()).arg(b.zmp.y())));
    QVERIFY2((b.cop - centre).norm() < 1e-3, qPrintable(QString("cop (%1, %2)").arg(b.cop.x()).arg(b.cop.y())));
    QVERIFY(b.zmp_inside_raw && b.zmp_inside);
    // the polygon is the box's 0.2 m square footprint around the centre
    QCOMPARE(b.support_points, 4);
    QCOMPARE(b.support.size(), std::size_t{4});
    QVERIFY2(std::abs(b.support.Area() - 0.04) < 0.002, qPrintable(QString::number(b.support.Area())));
    QVERIFY((b.support_centre - centre).norm() < 1e-3);
    QVERIFY(std::abs(b.zmp_margin - 0.1) < 2e-3);
    QVERIFY(b.support_scale < 0.02);
    // at rest: c-ddot = 0, the ground carries the weight, XCoM = CoM
    QVERIFY(b.com_acc.norm() < 0.05);
    QVERIFY(std::abs(b.normal_force - 10 * 9.81) < 0.5);
    QVERIFY((b.xcom - b.com.head<2>()).norm() < 1e-3);
    QVERIFY(std::abs(b.com.z() - 0.1) < 2e-3);
  }

  // Table 11 on the sole cells, by hand: at rest the CoP is under the CoM, (0.325, 0.2); both
  // soles carry half the weight, so the domain is the hull of all eight cells, x in [0.2, 0.4],
  // y in [0, 0.4], centre (0.3, 0.2); the CoP's gauge is 0.025 / 0.1 = 0.25 (inside 40 %, not 20 %)
  void soleCellsGiveTableElevensCopAndDomain() {
    Scene s(kPlankOnSoleCells);
    s.Step(500);
    BalanceEstimator est(s.m.get());
    const BalanceState& b = est.Update(s.m.get(), s.d.get(), Eigen::Vector3d::Zero());
    const QString got = QString("sole cop (%1, %2), centre (%3, %4), area %5, scale %6")
                            .arg(b.sole_cop.x()).arg(b.sole_cop.y()).arg(b.sole_support_centre.x())
                            .arg(b.sole_support_centre.y()).arg(b.sole_support.Area()).arg(b.cop_support_scale);
    QVERIFY2((b.sole_cop - Eigen::Vector2d(0.325, 0.2)).norm() < 1e-3, qPrintable(got));
    QVERIFY2(std::abs(b.sole_support.Area() - 0.2 * 0.4) < 1e-4, qPrintable(got));
    QVERIFY2((b.sole_support_centre - Eigen::Vector2d(0.3, 0.2)).norm() < 1e-3, qPrintable(got));
    QVERIFY2(std::abs(b.cop_support_scale - 0.25) < 0.01, qPrintable(got));
    // the contact CoP is the same point here (each corner contact lies in one cell)
    QVERIFY2((b.cop - b.sole_cop).norm() < 1e-3, qPrintable(got));
  }

  // a model without the sole cells uses the contacts: the contact CoP in the contact hull
  void withoutSoleCellsTableElevenFallsBackToTheContacts() {
    Scene s(kRestingBox);
    s.Step(500);
    BalanceEstimator est(s.m.get());
    const BalanceState& b = est.Update(s.m.get(), s.d.get(), Eigen::Vector3d::Zero());
    QCOMPARE(b.sole_cop, b.cop);
    QCOMPARE(b.sole_support.size(), b.support.size());
    QCOMPARE(b.sole_support_centre, b.support_centre);
    QVERIFY2(b.cop_support_scale < 0.02, qPrintable(QString::number(b.cop_support_scale)));
  }

  // the shipped model standing still: both soles loaded, the domain spans both feet (the
  // hull of the corner cells: 0.157 m long, 2 x 0.0849 + 0.07 m wide), the CoP inside it
  void standingModelsCopIsInsideTheFullDomain() {
    SimConfig c;
    ExoSimulation sim(c, test::StandingGait(test::kQuietStanceLean));
    sim.Reset(0);
    const double both_feet = 0.157 * (2 * 0.084887 + 0.07);
    double worst = 0;
    for (int i = 0; i < 50; ++i) {
      QCOMPARE(sim.Step(test::StandingTargets(test::kQuietStanceLean)), TickStatus::kOk);
      const BalanceState& b = sim.Balance();
      if (sim.Time() < 0.2) continue;
      worst = std::max(worst, b.cop_support_scale);
      QVERIFY2(std::abs(b.sole_support.Area() - both_feet) < 0.05 * both_feet,
               qPrintable(QString("domain %1 m^2, both feet %2").arg(b.sole_support.Area()).arg(both_feet)));
      RobotState state;
      sim.FillState(&state);
      QCOMPARE(state.cop_support_scale, b.cop_support_scale);
      QCOMPARE(state.cop, b.sole_cop);
    }
    qInfo("standing: largest CoP support scale %.3f", worst);
    QVERIFY2(worst < 1.0, qPrintable(QString("CoP support scale up to %1").arg(worst)));
  }

  void appliedForcesEnterTheComAcceleration() {
    // 20 N pushes the resting box at its centre of mass, friction holds it: c-ddot = 0, so the
    // cart-table ZMP stays at the CoM, while the CoP moves 20 N x 0.1 m / 98 N = 2 cm forward
    Scene s(kRestingBox);
    s.Step(250);
    s.d->xfrc_applied[6 * 1 + 0] = 20;
    s.Step(250);
    BalanceEstimator est(s.m.get());
    const Eigen::Vector3d push(20, 0, 0);
    const BalanceState& b = est.Update(s.m.get(), s.d.get(), push);
    QVERIFY2(b.com_acc.norm() < 0.05, qPrintable(QString::number(b.com_acc.norm())));
    QVERIFY2((b.zmp - b.com.head<2>()).norm() < 1e-3, qPrintable(QString::number(b.zmp.x())));
    QVERIFY2(std::abs(b.cop.x() - (0.3 + 0.1 * 20 / 98.1)) < 2e-3, qPrintable(QString::number(b.cop.x())));
    // without the applied force the estimate would see a 2 m/s^2 deceleration that is not there
    BalanceEstimator blind(s.m.get());
    const BalanceState& wrong = blind.Update(s.m.get(), s.d.get(), Eigen::Vector3d::Zero());
    QVERIFY(std::abs(wrong.com_acc.x() + 2.0) < 0.05);
  }

  void freeFallHasNoSupport() {
    Scene s(kRestingBox);
    s.d->qpos[2] = 1.0;
    mj_forward(s.m.get(), s.d.get());
    BalanceEstimator est(s.m.get());
    const BalanceState& b = est.Update(s.m.get(), s.d.get(), Eigen::Vector3d::Zero());
    QCOMPARE(b.support.size(), std::size_t{0});
    QCOMPARE(b.support_points, 0);
    QVERIFY(!b.zmp_inside_raw && !b.zmp_inside);
    QVERIFY(std::abs(b.com_acc.z() + 9.81) < 1e-9);
    QVERIFY(!b.balanced_raw && !b.balanced);  // no support: nothing to step from
  }

  // b = one-step capturability (core/control/balance_flag.h): the resting box, CoM 0.1 m high,
  // ω0 = √(9.81 / 0.1) = 9.90 1/s, may have its XCoM up to 0.88 m · e^{-0.2 · 9.90} = 0.121 m
  // outside its 0.2 m square. Sliding at v, the XCoM is v / ω0 ahead of the CoM, 0.1 m from the
  // front edge: b = 1 up to v = (0.1 + 0.121) · 9.90 = 2.19 m/s.
  void bIsOneStepCapturability_data() {
    QTest::addColumn<double>("speed");
    QTest::addColumn<bool>("balanced");
    QTest::newRow("at rest") << 0.0 << true;
    QTest::newRow("1 m/s: XCoM inside") << 1.0 << true;
    QTest::newRow("2.1 m/s: outside, within reach") << 2.1 << true;
    QTest::newRow("2.3 m/s: beyond reach") << 2.3 << false;
    QTest::newRow("backward 2.3 m/s") << -2.3 << false;
  }
  void bIsOneStepCapturability() {
    QFETCH(double, speed);
    QFETCH(bool, balanced);
    Scene s(kRestingBox);
    s.Step(500);
    s.d->qvel[0] = speed;
    mj_forward(s.m.get(), s.d.get());
    BalanceEstimator est(s.m.get());
    const BalanceState& b = est.Update(s.m.get(), s.d.get(), Eigen::Vector3d::Zero());
    const double omega0 = std::sqrt(9.81 / b.com.z());
    QVERIFY(std::abs(b.capture_distance - 0.88 * std::exp(-0.2 * omega0)) < 1e-12);
    QVERIFY(std::abs(b.capture_distance - 0.121) < 2e-3);
    QVERIFY2(std::abs(b.xcom_margin - (0.1 - std::abs(speed) / omega0)) < 3e-3, qPrintable(QString::number(b.xcom_margin)));
    QCOMPARE(b.balanced_raw, balanced);
    QCOMPARE(b.balanced, balanced);  // a fresh estimator takes the first estimate as is
  }

  // The trap of DESIGN.md on a rigid body: a column tipped over its front edge. The CoP is a
  // weighted mean of the contact points and sits on the edge all the way down; the cart-table
  // ZMP leaves the contact hull before the column lands on its side.
  void tippingColumnZmpLeavesBeforeItLands() {
    Scene s(kColumn);
    // rotate about the front bottom edge (x = +0.05 from the centre) at 1.5 rad/s; tipping over
    // needs about 1.06 rad/s (raise the CoM from 0.25 to 0.255 m)
    const double w = 1.5;
    s.d->qvel[0] = 0.25 * w;
    s.d->qvel[2] = 0.05 * w;
    s.d->qvel[4] = w;
    BalanceEstimator est(s.m.get());
    double t_out = -1, t_land = -1, worst_cop = 0, max_zmp_out = 0;
    for (int i = 0; i < 1000 && t_land < 0; ++i) {
      mj_step(s.m.get(), s.d.get());
      const BalanceState& b = est.Update(s.m.get(), s.d.get(), Eigen::Vector3d::Zero());
      if (b.com.z() < 0.06) {  // lying on its side: CoM at the half width 0.05 m
        t_land = s.d->time;
        break;
      }
      if (b.support.size() == 0) continue;  // airborne tick while it rocks
      worst_cop = std::max(worst_cop, Outside(b.support, b.cop));
      max_zmp_out = std::max(max_zmp_out, Outside(b.support, b.zmp));
      if (t_out < 0 && Outside(b.support, b.zmp) > 0.03) t_out = s.d->time;
    }
    qInfo("column: ZMP > 3 cm off the hull at %.3f s, lands at %.3f s; CoP at most %.2g m off", t_out,
          t_land, worst_cop);
    QVERIFY2(t_land > 0, "the column did not fall over");
    QVERIFY2(t_out > 0, qPrintable(QString("cart-table ZMP at most %1 m off the hull").arg(max_zmp_out)));
    QVERIFY2(t_out < t_land - 0.05, qPrintable(QString("ZMP out at %1 s, landed at %2 s").arg(t_out).arg(t_land)));
    QVERIFY2(worst_cop < 1e-3, qPrintable(QString("CoP %1 m off the contact hull").arg(worst_cop)));
  }

  // The same with a support polygon that keeps its area: the sole stays flat, the CoP stays
  // inside it, the ZMP flag goes to 0 before the pendulum hits the floor.
  void pendulumOnAFootZmpLeavesTheSoleBeforeTheFall() {
    Scene s(kPendulumOnFoot);
    s.d->qpos[7] = 0.05;  // ankle tilted 0.05 rad forward
    const int leg = mj_name2id(s.m.get(), mjOBJ_BODY, "pendulum");
    BalanceEstimator est(s.m.get());
    double t_b0 = -1, t_hit = -1;
    bool cop_inside_while_flat = true;
    int flat_ticks_outside = 0;
    for (int i = 0; i < 2000 && t_hit < 0; ++i) {
      mj_step(s.m.get(), s.d.get());
      for (int c = 0; c < s.d->ncon; ++c) {
        const mjContact& con = s.d->contact[c];
        if (s.m->geom_bodyid[con.geom1] == leg || s.m->geom_bodyid[con.geom2] == leg) t_hit = s.d->time;
      }
      if (t_hit > 0) break;
      const BalanceState& b = est.Update(s.m.get(), s.d.get(), Eigen::Vector3d::Zero());
      if (i < 10) continue;  // initial settling on the floor
      if (b.support.size() == 4) {
        cop_inside_while_flat = cop_inside_while_flat && b.support.Contains(b.cop);
        if (!b.zmp_inside_raw) ++flat_ticks_outside;
      }
      if (t_b0 < 0 && !b.zmp_inside) t_b0 = s.d->time;
    }
    qInfo("pendulum: ZMP flag 0 at %.3f s, hits the floor at %.3f s, %d flat-sole ticks with ZMP out", t_b0,
          t_hit, flat_ticks_outside);
    QVERIFY2(t_hit > 0, "the pendulum did not reach the floor");
    QVERIFY2(t_b0 > 0 && t_b0 < t_hit - 0.1, qPrintable(QString("ZMP flag 0 at %1 s, hit at %2 s").arg(t_b0).arg(t_hit)));
    QVERIFY2(flat_ticks_outside >= 10, qPrintable(QString("%1 ticks").arg(flat_ticks_outside)));
    QVERIFY(cop_inside_while_flat);
  }

  // The shipped model standing in its neutral pose, pushed backward at the pelvis: the
  // cart-table ZMP leaves the (still two-footed, full-area) polygon long before the fall, and
  // in the last half second the CoP sits on the heel edge while the ZMP is far behind it.
  // b (capturability) is 1 while it stands and 0 before it falls.
  void pushedExoZmpLeavesBeforeTheFall() {
    SimConfig c;
    ExoSimulation sim(c, test::StandingGait());
    const Protocol p = Protocol::FromJson(R"({"name": "backward push", "events": [
        {"trigger": {"type": "time", "at_s": 0.5}, "segment": "pelvis", "kind": "push",
         "magnitude_n": 400, "direction": [-1, 0, 0], "duration_s": 0.3}]})");
    sim.SetProtocol(p, 7);
    sim.Reset(0);
    double t_out = -1, t_fall = -1, t_zmp0 = -1, t_b0 = -1;
    int late_trap_ticks = 0;
    for (int i = 0; i < 250; ++i) {
      const TickStatus st = sim.Step(test::ZeroTargets());
      const BalanceState& b = sim.Balance();
      if (st == TickStatus::kFallen) {
        t_fall = sim.Time();
        break;
      }
      QCOMPARE(st, TickStatus::kOk);
      if (sim.Time() < 0.5) {
        QVERIFY2(sim.Time() < 0.1 || b.zmp_inside, qPrintable(QString("ZMP out before the push at %1 s").arg(sim.Time())));
        QVERIFY2(sim.Time() < 0.1 || b.balanced, qPrintable(QString("b = 0 before the push at %1 s").arg(sim.Time())));
        continue;
      }
      if (t_out < 0 && b.support.size() >= 3 && !b.zmp_inside_raw && b.zmp_margin < -0.02) {
        t_out = sim.Time();
        QVERIFY2(b.support.Contains(b.cop), "CoP outside the polygon");
      }
      if (t_zmp0 < 0 && !b.zmp_inside) t_zmp0 = sim.Time();
      if (t_b0 < 0 && !b.balanced) t_b0 = sim.Time();
      if (t_fall < 0 && b.support.size() > 0 && Outside(b.support, b.zmp) > 0.05 &&
          Outside(b.support, b.cop) < 2e-3) {
        ++late_trap_ticks;
      }
    }
    qInfo("pushed exo: ZMP out of the full polygon at %.2f s, ZMP flag 0 at %.2f s, b = 0 at %.2f s, fall at "
          "%.2f s, %d trap ticks", t_out, t_zmp0, t_b0, t_fall, late_trap_ticks);
    QVERIFY2(t_fall > 0, "a 400 N, 0.3 s backward push did not topple the standing model");
    QVERIFY2(t_out > 0 && t_out < t_fall - 0.3, qPrintable(QString("ZMP out at %1 s, fall at %2 s").arg(t_out).arg(t_fall)));
    QVERIFY2(t_zmp0 > 0 && t_zmp0 < t_fall - 0.3, qPrintable(QString("ZMP flag 0 at %1 s, fall at %2 s").arg(t_zmp0).arg(t_fall)));
    QVERIFY2(t_b0 > 0 && t_b0 < t_fall, qPrintable(QString("b = 0 at %1 s, fall at %2 s").arg(t_b0).arg(t_fall)));
    QVERIFY2(late_trap_ticks >= 5, qPrintable(QString("%1 ticks with ZMP > 5 cm out and CoP on the hull").arg(late_trap_ticks)));
  }

  void debounceIgnoresASingleTickGlitch_data() {
    QTest::addColumn<int>("ticks");
    QTest::newRow("default (2)") << BalanceConfig{}.debounce_ticks;
    QTest::newRow("1: no debounce") << 1;
    QTest::newRow("3") << 3;
  }
  void debounceIgnoresASingleTickGlitch() {
    QFETCH(int, ticks);
    Scene s(kRestingBox);
    s.Step(500);
    BalanceConfig config;
    config.debounce_ticks = ticks;
    BalanceEstimator est(s.m.get(), config);
    const Eigen::Vector3d none = Eigen::Vector3d::Zero();
    // a fictitious 500 N horizontal force for one estimate: c-ddot 50 m/s^2, ZMP 0.5 m away
    const Eigen::Vector3d glitch(500, 0, 0);
    QVERIFY(est.Update(s.m.get(), s.d.get(), none).zmp_inside);
    for (int round = 0; round < 2; ++round) {
      // ticks - 1 glitches in a row: b holds
      for (int k = 0; k + 1 < ticks; ++k) {
        const BalanceState& b = est.Update(s.m.get(), s.d.get(), glitch);
        QVERIFY(!b.zmp_inside_raw);
        QVERIFY2(b.zmp_inside, qPrintable(QString("b flipped after %1 glitch ticks").arg(k + 1)));
      }
      QVERIFY(est.Update(s.m.get(), s.d.get(), none).zmp_inside);  // the glitch is over
    }
    // `ticks` in a row: b follows
    for (int k = 0; k < ticks; ++k) est.Update(s.m.get(), s.d.get(), glitch);
    QVERIFY(!est.State().zmp_inside);
    // and back only after `ticks` good estimates
    for (int k = 0; k + 1 < ticks; ++k) QVERIFY(!est.Update(s.m.get(), s.d.get(), none).zmp_inside);
    QVERIFY(est.Update(s.m.get(), s.d.get(), none).zmp_inside);
    // Reset: the next estimate is taken as is
    est.Reset();
    QVERIFY(!est.Update(s.m.get(), s.d.get(), glitch).zmp_inside);
  }
};

QTEST_APPLESS_MAIN(BalanceTest)
#include "balance_test.moc"
