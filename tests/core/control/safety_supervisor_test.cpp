#include <QtTest>

#include <cmath>
#include <limits>

#include "core/control/safety_supervisor.h"

using namespace exo;

namespace {
// a state at rest in the middle of every exo joint's range, with targets equal to it
void Neutral(RobotState* s, JointTargets* t) {
  *s = RobotState{};
  *t = JointTargets{};
  for (std::size_t j : kExoJointIndex) {
    s->q[j] = j == kExoJointIndex[0] || j == kExoJointIndex[1] ? -0.3 : 0.5;
    t->q[j] = s->q[j];
  }
}
}  // namespace

class SafetySupervisorTest : public QObject {
  Q_OBJECT
 private slots:
  void passesAValidCommand() {
    SafetySupervisor sup;
    RobotState s;
    JointTargets t;
    Neutral(&s, &t);
    const JointTargets before = t;
    const SafetyVerdict v = sup.Check(s, {}, false, &t);
    QCOMPARE(v.reaction, SafetyReaction::kNone);
    QVERIFY(t.q == before.q);
  }

  void reacts_data() {
    QTest::addColumn<int>("condition");
    QTest::addColumn<int>("reaction");
    QTest::addColumn<int>("code");
    QTest::newRow("non-finite") << 0 << int(SafetyReaction::kHold) << int(kSafetyNonFinite);
    QTest::newRow("range") << 1 << int(SafetyReaction::kClamped) << int(kSafetyRange);
    QTest::newRow("force 181 N") << 2 << int(SafetyReaction::kWarn) << int(kSafetyForce);
    QTest::newRow("force 311 N") << 7 << int(SafetyReaction::kHold) << int(kSafetyForceLimit);
    QTest::newRow("speed") << 3 << int(SafetyReaction::kStop) << int(kSafetySpeed);
    QTest::newRow("heartbeat") << 4 << int(SafetyReaction::kStop) << int(kSafetyHeartbeat);
    QTest::newRow("emcy") << 5 << int(SafetyReaction::kStop) << int(kSafetyEmcy);
    QTest::newRow("bus") << 6 << int(SafetyReaction::kStop) << int(kSafetyBus);
  }
  void reacts() {
    QFETCH(int, condition);
    QFETCH(int, reaction);
    QFETCH(int, code);
    SafetySupervisor sup;
    RobotState s;
    JointTargets t;
    Neutral(&s, &t);
    BackendHealth h;
    const std::size_t knee = kExoJointIndex[static_cast<int>(ExoJoint::kRightKnee)];
    switch (condition) {
      case 0: t.q[knee] = std::numeric_limits<double>::quiet_NaN(); break;
      case 1: t.q[knee] = 2.35; break;  // limit 2.3 (first tick: no rate limit yet)
      case 2: s.force_n = 181; break;
      case 3: s.qd[knee] = 8.5; break;
      case 4: h.heartbeat_lost = true; break;
      case 5: h.emcy = true; break;
      case 6: h.bus_error = true; break;
      case 7: s.force_n = 311; break;
    }
    const JointTargets before = t;
    const SafetyVerdict v = sup.Check(s, h, false, &t);
    QCOMPARE(int(v.reaction), reaction);
    QCOMPARE(v.code, code);
    QVERIFY(v.onset);
    QVERIFY(std::string(v.message).size() > 10);
    if (reaction >= int(SafetyReaction::kHold)) {
      for (std::size_t j : kExoJointIndex) {
        QCOMPARE(t.q[j], s.q[j]);  // hold: the measured position, zero velocity
        QCOMPARE(t.qd[j], 0.0);
      }
    }
    if (condition == 1) QCOMPARE(t.q[knee], 2.3);
    if (reaction == int(SafetyReaction::kWarn)) {
      QVERIFY(t.q == before.q);  // a warning leaves the command to the controller
      QVERIFY(t.qd == before.qd);
    }
  }

  void forceAtThresholdPassesAndAtTheLimitWarns() {
    SafetySupervisor sup;
    RobotState s;
    JointTargets t;
    Neutral(&s, &t);
    s.force_n = 180;
    SafetyVerdict v = sup.Check(s, {}, false, &t);
    QCOMPARE(v.reaction, SafetyReaction::kNone);
    QVERIFY(!v.force_above_threshold);
    s.force_n = 300.00000000000006;  // a strap saturated at the hip's f_max, after rounding
    v = sup.Check(s, {}, false, &t);
    QCOMPARE(v.reaction, SafetyReaction::kWarn);
    QVERIFY(v.force_above_threshold);
  }

  // the force flag is set above the threshold whatever outranks the warning in the reaction
  void forceAboveThresholdShowsUnderAClampAndAHold() {
    SafetySupervisor sup;
    RobotState s;
    JointTargets t;
    Neutral(&s, &t);
    sup.Check(s, {}, false, &t);
    s.force_n = 200;
    t.q[kExoJointIndex[0]] -= 0.5;  // rate-limited: kClamped outranks kWarn
    SafetyVerdict v = sup.Check(s, {}, false, &t);
    QCOMPARE(v.reaction, SafetyReaction::kClamped);
    QVERIFY(v.force_above_threshold);
    s.force_n = 311;  // above the hold limit
    v = sup.Check(s, {}, false, &t);
    QCOMPARE(v.reaction, SafetyReaction::kHold);
    QVERIFY(v.force_above_threshold);
  }

  void rateLimitsSteps() {
    SafetySupervisor sup;
    RobotState s;
    JointTargets t;
    Neutral(&s, &t);
    QCOMPARE(sup.Check(s, {}, false, &t).reaction, SafetyReaction::kNone);
    const std::size_t hip = kExoJointIndex[0];
    const double last = t.q[hip];
    t.q[hip] = last - 0.5;  // a 0.5 rad jump in one tick; the limit is 0.1 rad
    const SafetyVerdict v = sup.Check(s, {}, false, &t);
    QCOMPARE(v.reaction, SafetyReaction::kClamped);
    QCOMPARE(v.code, int(kSafetyRate));
    QVERIFY(std::abs(t.q[hip] - (last - 0.1)) < 1e-12);
    // the same condition next tick is not a new onset
    t.q[hip] -= 0.5;
    QVERIFY(!sup.Check(s, {}, false, &t).onset);
  }

  void intermittentConditionIsOneEvent() {
    // a command clamped every other tick for 2 s is one episode; after a quiet second, a new one
    SafetySupervisor sup;
    RobotState s;
    JointTargets t;
    Neutral(&s, &t);
    const std::size_t hip = kExoJointIndex[0];
    QCOMPARE(sup.Check(s, {}, false, &t).reaction, SafetyReaction::kNone);
    int onsets = 0, clamps = 0;
    for (int tick = 0; tick < 100; ++tick) {
      if (tick % 2 == 0) t.q[hip] += 0.5;  // a jump every other tick, the last command otherwise
      const SafetyVerdict v = sup.Check(s, {}, false, &t);
      clamps += v.code == kSafetyRate ? 1 : 0;
      onsets += v.onset ? 1 : 0;
      t.q[hip] = std::min(t.q[hip], 0.0);  // stay inside the hip's range
    }
    QCOMPARE(clamps, 50);
    QCOMPARE(onsets, 1);
    for (int tick = 0; tick <= sup.Limits().event_quiet_ticks; ++tick) {
      QCOMPARE(sup.Check(s, {}, false, &t).reaction, SafetyReaction::kNone);
    }
    t.q[hip] -= 0.5;
    QVERIFY(sup.Check(s, {}, false, &t).onset);
    // a different condition is its own event, and Reset forgets what was seen
    s.force_n = 200;
    QVERIFY(sup.Check(s, {}, false, &t).onset);
    sup.Reset();
    QVERIFY(sup.Check(s, {}, false, &t).onset);
  }

  void stopsAfterRepeatedOverruns() {
    SafetySupervisor sup;
    RobotState s;
    JointTargets t;
    Neutral(&s, &t);
    QCOMPARE(sup.Check(s, {}, true, &t).reaction, SafetyReaction::kNone);
    QCOMPARE(sup.Check(s, {}, true, &t).reaction, SafetyReaction::kNone);
    QCOMPARE(sup.Check(s, {}, true, &t).reaction, SafetyReaction::kStop);
    sup.Reset();
    QCOMPARE(sup.Check(s, {}, true, &t).reaction, SafetyReaction::kNone);
  }
};

QTEST_APPLESS_MAIN(SafetySupervisorTest)
#include "safety_supervisor_test.moc"
