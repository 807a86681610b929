// Tests of the wearer's own hip and knee torque (WearerMuscles, core/sim/exo_simulation.h) and
// of what the cuffs feel of it (WearerCuffForceN, core/control/recognizer_input.h).

#include <QtTest>
#include <cmath>

#include "core/control/recognizer_input.h"
#include "core/sim/exo_simulation.h"
#include "tests/core/sim/sim_test_support.h"

namespace exo {

class WearerMusclesTest : public QObject {
  Q_OBJECT

  static constexpr std::size_t kHip = static_cast<std::size_t>(ExoJoint::kRightHip);
  static constexpr std::size_t kKnee = static_cast<std::size_t>(ExoJoint::kRightKnee);

  // one step from standing with the wearer aiming `offset` rad away on the right hip and knee
  static ExoSimulation StepWithAim(double strength, double offset, bool aim = true) {
    SimConfig c;
    c.wearer.strength = strength;
    ExoSimulation sim(c, test::StandingGait(test::kQuietStanceLean));
    JointTargets t = test::StandingTargets(test::kQuietStanceLean);
    if (aim) {
      KeepWearerAim(&t);
      t.wearer_q[kHip] += offset;
      t.wearer_q[kKnee] += offset;
    }
    sim.Step(t);
    return sim;
  }

 private slots:
  // a large aim error saturates at strength x 1 N m/kg x 74.25 kg, with the error's sign
  void torqueIsBoundedByStrength_data() {
    QTest::addColumn<double>("strength");
    QTest::newRow("healthy adult") << 1.0;
    QTest::newRow("half") << 0.5;
    QTest::newRow("passive") << 0.0;
  }
  void torqueIsBoundedByStrength() {
    QFETCH(double, strength);
    const double limit = strength * 1.0 * kTable8HumanMassKg;
    const ExoSimulation ahead = StepWithAim(strength, 1.0);
    const ExoSimulation behind = StepWithAim(strength, -1.0);
    QCOMPARE(ahead.WearerTorque(ExoJoint::kRightHip), limit);
    QCOMPARE(ahead.WearerTorque(ExoJoint::kRightKnee), limit);
    QCOMPARE(behind.WearerTorque(ExoJoint::kRightHip), -limit);
    // the left joints aim where they are held: small torque only
    QVERIFY(std::abs(ahead.WearerTorque(ExoJoint::kLeftHip)) < 0.2 * std::max(limit, 1.0));
  }

  // inside the limit the torque is the scaled PD law: 540 N m/rad x strength x error
  void smallErrorsFollowThePdLaw() {
    const double offset = 0.02;
    const ExoSimulation sim = StepWithAim(1.0, offset);
    const double q = sim.JointAngle(kExoJointIndex[kHip]);
    const double qd = sim.JointVelocity(kExoJointIndex[kHip]);
    // the torque was computed at the last physics step's state, a few ms before this one
    const double expected = 540 * (test::kQuietStanceLean + offset - q) + 54 * (0 - qd);
    QVERIFY2(std::abs(sim.WearerTorque(ExoJoint::kRightHip) - expected) < 2.0,
             qPrintable(QString("%1 vs %2").arg(sim.WearerTorque(ExoJoint::kRightHip)).arg(expected)));
  }

  // no aim (a backend or test that sets none): the wearer adds nothing
  void withoutAnAimTheWearerIsPassive() {
    const ExoSimulation sim = StepWithAim(1.0, 1.0, /*aim=*/false);
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      QCOMPARE(sim.WearerTorque(static_cast<ExoJoint>(e)), 0.0);
    }
  }

  // the cuffs: the hip's torque over the thigh strap's 0.24 m, the knee's over the shank's 0.19 m
  void cuffForceIsTorqueOverLever() {
    QCOMPARE(WearerCuffForceN({24.0, 0, 0, 0}), 100.0);
    QCOMPARE(WearerCuffForceN({0, 0, -19.0, 0}), 100.0);
    QCOMPARE(WearerCuffForceN({12.0, 0, 0, 38.0}), 200.0);
    QCOMPARE(WearerCuffForceN({0, 0, 0, 0}), 0.0);
  }

  void strengthOutOfRangeIsRefused() {
    SimConfig c;
    c.wearer.strength = 1.5;
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument,
                             ExoSimulation(c, test::StandingGait(test::kQuietStanceLean)));
  }
};

}  // namespace exo

QTEST_APPLESS_MAIN(exo::WearerMusclesTest)
#include "wearer_muscles_test.moc"
