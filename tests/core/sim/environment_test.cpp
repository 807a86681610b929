// ExoEnvironment (core/sim/exo_environment.h): reproducible resets, the spec-v4 observation
// layout (core/control/observation.h), the rewards of §2.2 by hand, Table 2/10 stages and the
// episode's end, and the training-only yield reward.
#include <QtTest>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "core/control/observation.h"
#include "core/sim/curriculum.h"
#include "core/sim/exo_environment.h"
#include "tests/core/sim/sim_test_support.h"

using namespace exo;

Q_DECLARE_METATYPE(ForceLeg)

namespace {

using Obs = std::array<float, kObservationSize>;
using Act = std::array<float, kActionSize>;

ExoEnvironmentConfig Config(int stage = 1) {
  ExoEnvironmentConfig c;
  c.stage = Stage(stage);
  return c;
}

Act RandomAction(std::mt19937_64& rng, float scale) {
  std::uniform_real_distribution<float> u(-scale, scale);
  Act a;
  for (float& v : a) v = u(rng);
  return a;
}

// Steps `sim` under position control (ReferenceTargets) at least once, and on while `keep_on`
// holds for its balance state, at most `max_steps` times.
template <typename Predicate>
void StepReferenceWhile(ExoSimulation& sim, int max_steps, Predicate keep_on) {
  JointTargets t;
  int guard = 0;
  do {
    ReferenceTargets(sim.Reference(), &t);
    sim.Step(t);
  } while (keep_on(sim.Balance()) && ++guard < max_steps);
}

bool Same(const Obs& a, const Obs& b) { return std::memcmp(a.data(), b.data(), sizeof(float) * a.size()) == 0; }

}  // namespace

class EnvironmentTest : public QObject {
  Q_OBJECT
 private slots:
  void sizes() {
    ExoEnvironment env(Config(), test::WalkingGait());
    QCOMPARE(env.ObservationSize(), std::size_t{116});
    QCOMPARE(env.ActionSize(), std::size_t{60});
  }

  void resetIsDeterministicPerSeed() {
    // stage 4 also draws the random interaction forces from the episode's generator
    ExoEnvironment a(Config(4), test::WalkingGait()), b(Config(4), test::WalkingGait());
    Obs oa, ob, first;
    a.Reset(42, oa.data());
    b.Reset(42, ob.data());
    QVERIFY(Same(oa, ob));
    first = oa;
    std::mt19937_64 rng(5);
    for (int i = 0; i < 30; ++i) {
      const Act act = RandomAction(rng, 0.3f);
      const StepResult ra = a.Step(act.data(), oa.data());
      const StepResult rb = b.Step(act.data(), ob.data());
      QVERIFY2(Same(oa, ob), qPrintable(QString("step %1").arg(i)));
      QCOMPARE(ra.reward, rb.reward);
      QCOMPARE(ra.terminated, rb.terminated);
      if (ra.terminated || ra.truncated) break;
    }
    // a reset leaves nothing of the previous episode behind
    a.Reset(42, oa.data());
    QVERIFY(Same(oa, first));
    // another seed starts elsewhere in the clip
    b.Reset(43, ob.data());
    QVERIFY(!Same(oa, ob));
    QVERIFY(std::abs(a.Simulation().Phase() - b.Simulation().Phase()) > 1e-6);
    // reference-state initialisation: the start phases of 20 seeds spread over the cycle
    double lo = 1, hi = 0;
    for (uint64_t s = 0; s < 20; ++s) {
      a.Reset(s, oa.data());
      lo = std::min(lo, a.Simulation().Phase());
      hi = std::max(hi, a.Simulation().Phase());
    }
    QVERIFY2(lo < 0.2 && hi > 0.8, qPrintable(QString("%1 .. %2").arg(lo).arg(hi)));
    // without RSI every episode starts at phase 0
    ExoEnvironmentConfig fixed = Config();
    fixed.reference_start_share = 0;
    ExoEnvironment c(fixed, test::WalkingGait());
    c.Reset(7, oa.data());
    QCOMPARE(c.Simulation().Phase(), 0.0);
  }

  void observationLayout() {
    ExoEnvironment env(Config(), test::WalkingGait());
    Obs o;
    env.Reset(3, o.data());
    const Act zero{};
    for (int step = 0; step < 6; ++step) {
      if (step > 0) env.Step(zero.data(), o.data());
      const ExoSimulation& sim = env.Simulation();
      for (float v : o) QVERIFY(std::isfinite(v));
      for (std::size_t i = 0; i < kJointCount; ++i) {
        QCOMPARE(o[i], static_cast<float>(sim.Reference().q[i]));  // q-hat: the reference
        QCOMPARE(o[30 + i], static_cast<float>(sim.JointAngle(i)));
        QCOMPARE(o[60 + i], static_cast<float>(0.1 * sim.JointVelocity(i)));
      }
      QCOMPARE(o[90], static_cast<float>(sim.PelvisPosition().z()));
      // heading-frame velocity keeps the speed; vertical velocity as is
      const Eigen::Vector3d v = sim.PelvisVelocity();
      QVERIFY(std::abs(std::hypot(o[91], o[92]) - v.head<2>().norm()) < 1e-5);
      QVERIFY(std::abs(o[93] - v.z()) < 1e-6);
      for (int k = 0; k < 3; ++k) QCOMPARE(o[94 + k], static_cast<float>(sim.PelvisAngularVelocity()[k]));
      const Eigen::Vector3d up = sim.PelvisRotation().transpose() * Eigen::Vector3d::UnitZ();
      for (int k = 0; k < 3; ++k) QVERIFY(std::abs(o[97 + k] - up[k]) < 1e-6);
      QVERIFY(std::abs(std::sqrt(o[97] * o[97] + o[98] * o[98] + o[99] * o[99]) - 1) < 1e-5);
      const Eigen::Vector2d zmp_rel = sim.Balance().zmp - sim.PelvisPosition().head<2>();
      if (zmp_rel.norm() < 0.9) QVERIFY(std::abs(std::hypot(o[100], o[101]) - zmp_rel.norm()) < 1e-5);
      QVERIFY(std::abs(o[100]) <= 1 && std::abs(o[101]) <= 1);
      // the ZMP flag: exactly 0 or 1, and debounced
      QVERIFY(o[104] == 0.0f || o[104] == 1.0f);
      QCOMPARE(o[104] == 1.0f, sim.Balance().zmp_inside);
      QCOMPARE(o[105], 0.0f);  // no interaction force
      for (int k = 0; k < 4; ++k) QCOMPARE(o[106 + k], 0.0f);
      // phase on the unit circle at 2 pi phase
      QVERIFY(std::abs(o[110] * o[110] + o[111] * o[111] - 1) < 1e-6);
      const double angle = std::atan2(o[110], o[111]);
      const double expected = 2 * M_PI * sim.Phase();
      QVERIFY2(std::abs(std::remainder(angle - expected, 2 * M_PI)) < 1e-5,
               qPrintable(QString("%1 vs %2").arg(angle).arg(expected)));
      // heading: the pelvis yaw, on the unit circle
      const Eigen::Matrix3d& rot = sim.PelvisRotation();
      const double yaw = std::atan2(rot(1, 0), rot(0, 0));
      QVERIFY(std::abs(o[112] - std::sin(yaw)) < 1e-6 && std::abs(o[113] - std::cos(yaw)) < 1e-6);
      QCOMPARE(o[114], 0.0f);  // no strap force (v4)
      QCOMPARE(o[115], 0.0f);
    }
    // b takes both values: 0 once the walking model loses its balance, 1 in quiet stance
    bool zero_seen = o[104] == 0.0f;
    for (int step = 0; step < 200 && !zero_seen; ++step) {
      const StepResult r = env.Step(zero.data(), o.data());
      zero_seen = o[104] == 0.0f;
      if (r.terminated || r.truncated) break;
    }
    QVERIFY(zero_seen);
    ExoEnvironment standing(Config(), test::StandingGait(test::kQuietStanceLean));
    standing.Reset(3, o.data());
    for (int step = 0; step < 10; ++step) standing.Step(zero.data(), o.data());
    QCOMPARE(o[104], 1.0f);
  }

  void observationCarriesTheInteractionForce_data() {
    QTest::addColumn<ForceLeg>("leg");
    QTest::addColumn<double>("f_r");
    QTest::newRow("right thigh") << ForceLeg::kRightThigh << 120.0;
    QTest::newRow("left thigh") << ForceLeg::kLeftThigh << -150.0;
    QTest::newRow("right shank") << ForceLeg::kRightShank << -40.0;
    QTest::newRow("left shank") << ForceLeg::kLeftShank << -60.0;
  }
  void observationCarriesTheInteractionForce() {
    QFETCH(ForceLeg, leg);
    QFETCH(double, f_r);
    ExoEnvironment env(Config(), test::StandingGait(test::kQuietStanceLean));
    Obs o;
    env.Reset(1, o.data());
    const Act zero{};
    for (int i = 0; i < 10; ++i) env.Step(zero.data(), o.data());
    ExoSimulation& sim = env.Simulation();
    sim.Interaction().Start(sim.Data(), leg, f_r);
    env.Step(zero.data(), o.data());
    QVERIFY(sim.Interaction().Active());
    QCOMPARE(o[105], static_cast<float>(sim.Interaction().Magnitude() / 100.0));
    QVERIFY(o[105] > 0.2f);
    for (int k = 0; k < 4; ++k) QCOMPARE(o[106 + k], k == static_cast<int>(leg) ? 1.0f : 0.0f);
    // v4: the signed force in the joint's frame, so that the policy can tell which way to yield
    const Eigen::Vector3d& local = sim.Interaction().LocalForce();
    QCOMPARE(o[114], static_cast<float>(local.x() / 100.0));
    QCOMPARE(o[115], static_cast<float>(local.z() / 100.0));
    QVERIFY2((o[114] > 0) == (f_r > 0), qPrintable(QString("F_x/100 %1 for F_r %2").arg(o[114]).arg(f_r)));
    QVERIFY(std::abs(std::hypot(o[114], o[115]) - o[105]) < 1e-5);
  }

  void rewardsByHand() {
    ExoEnvironment env(Config(2), test::WalkingGait());
    Obs o;
    env.Reset(11, o.data());
    const Act zero{};
    const StageConfig stage = Stage(2);
    for (int step = 0; step < 15; ++step) {
      const double x0 = env.Simulation().PelvisPosition().x();
      const StepResult r = env.Step(zero.data(), o.data());
      const ExoSimulation& sim = env.Simulation();
      double error = 0;
      for (std::size_t i = 0; i < kJointCount; ++i) error += std::abs(sim.JointAngle(i) - sim.Reference().q[i]);
      const RewardTerms& t = env.LastRewards();
      QVERIFY2(std::abs(t.r_h - std::exp(-0.5 * error)) < 1e-12, qPrintable(QString::number(t.r_h)));
      QVERIFY(t.r_h > 0 && t.r_h <= 1);
      const double r_f = 0.5 * (sim.PelvisPosition().x() - x0);
      QVERIFY(std::abs(t.r_f - r_f) < 1e-12);
      QCOMPARE(t.r_b, (sim.Balance().balanced && r_f > 0.005) ? 1.0 : 0.0);
      QCOMPARE(t.r_s, 1.0);  // no interaction force
      const double total = 1.75 * t.r_h + 0.7 * t.r_f + 0.325 * t.r_b;  // Table 2, training 2
      QVERIFY(std::abs(t.Total(stage) - total) < 1e-12);
      QVERIFY(std::abs(r.reward - total) < 1e-12);
      if (r.terminated) break;
    }
  }

  // r_b = 1 iff b = 1 and r_f > 0.005: the pelvis advanced more than 1 cm in the 20 ms
  // control step, i.e. faster than 0.5 m/s at 50 Hz
  void balanceRewardThreshold_data() {
    QTest::addColumn<double>("advance_m");
    QTest::addColumn<double>("r_b");
    QTest::newRow("standing still") << 0.0 << 0.0;
    QTest::newRow("backward") << -0.02 << 0.0;
    QTest::newRow("0.98 cm (0.49 m/s)") << 0.0098 << 0.0;
    QTest::newRow("1.02 cm (0.51 m/s)") << 0.0102 << 1.0;
    QTest::newRow("2 cm (1 m/s)") << 0.02 << 1.0;
  }
  void balanceRewardThreshold() {
    QFETCH(double, advance_m);
    QFETCH(double, r_b);
    QCOMPARE(SimConfig{}.control_dt, 0.02);
    ExoSimulation sim(SimConfig{}, test::StandingGait(test::kQuietStanceLean));
    for (int i = 0; i < 25; ++i) sim.Step(test::StandingTargets(test::kQuietStanceLean));
    QVERIFY(sim.Balance().balanced);
    const double x = sim.PelvisPosition().x();
    const RewardTerms t = ComputeRewards(sim, x - advance_m);
    QVERIFY(std::abs(t.r_f - 0.5 * advance_m) < 1e-12);
    QCOMPARE(t.r_b, r_b);
  }

  void balanceRewardNeedsB() {
    // the walking model under position control soon drifts beyond one step's reach
    ExoSimulation sim(SimConfig{}, test::WalkingGait());
    StepReferenceWhile(sim, 100, [](const BalanceState& b) { return b.balanced; });
    QVERIFY(!sim.Balance().balanced);
    QCOMPARE(ComputeRewards(sim, sim.PelvisPosition().x() - 0.05).r_b, 0.0);
  }

  void complianceRewardByHand_data() {
    QTest::addColumn<ForceLeg>("leg");
    QTest::addColumn<double>("f_r");
    QTest::addColumn<double>("f_max");
    QTest::newRow("thigh below f_min") << ForceLeg::kRightThigh << 5.0 << 300.0;
    QTest::newRow("thigh 120 N") << ForceLeg::kRightThigh << 120.0 << 300.0;
    QTest::newRow("thigh 280 N") << ForceLeg::kLeftThigh << 280.0 << 300.0;
    QTest::newRow("shank 40 N") << ForceLeg::kRightShank << -40.0 << 65.0;
    QTest::newRow("shank beyond f_max") << ForceLeg::kLeftShank << -300.0 << 65.0;
  }
  void complianceRewardByHand() {
    QFETCH(ForceLeg, leg);
    QFETCH(double, f_r);
    QFETCH(double, f_max);
    ExoSimulation sim(SimConfig{}, test::StandingGait(test::kQuietStanceLean));
    for (int i = 0; i < 10; ++i) sim.Step(test::StandingTargets(test::kQuietStanceLean));
    sim.Interaction().Start(sim.Data(), leg, f_r);
    const double fx = sim.Interaction().Magnitude();
    QVERIFY2(fx >= std::abs(f_r) - 1e-9 && fx < std::abs(f_r) + 10, qPrintable(QString::number(fx)));
    QCOMPARE(sim.Interaction().FMax(), f_max);
    const double expected = fx < 10 ? 1.0 : std::pow(std::max(0.0, (f_max - fx) / f_max), 3);
    const RewardTerms t = ComputeRewards(sim, sim.PelvisPosition().x());
    QVERIFY2(std::abs(t.r_s - expected) < 1e-12, qPrintable(QString("%1 vs %2").arg(t.r_s).arg(expected)));
    if (std::abs(f_r) > f_max) QCOMPARE(t.r_s, 0.0);
  }

  void stagesFollowTables2And10() {
    const struct {
      double w_h, w_f, w_b, w_s, gamma, friction, p_init;
    } table[4] = {{1.75, 0.75, 0, 0, 0.98, 1.0, 0},
                  {1.75, 0.7, 0.325, 0, 0.98, 1.0, 0},
                  {1.75, 0.7, 0.325, 0, 0.99, 1.7, 0},
                  {0.75, 0.75, 0.5, 0.5, 0.99, 1.7, 0.03}};
    const long long steps[4] = {665748, 3556328, 2024392, 8844696};
    for (int n = 1; n <= 4; ++n) {
      const StageConfig s = Stage(n);
      const auto& e = table[n - 1];
      QCOMPARE(s.stage, n);
      QCOMPARE(s.w_h, e.w_h);
      QCOMPARE(s.w_f, e.w_f);
      QCOMPARE(s.w_b, e.w_b);
      QCOMPARE(s.w_s, e.w_s);
      QCOMPARE(s.gamma, e.gamma);
      QCOMPARE(s.friction, e.friction);
      QCOMPARE(s.force_init_probability, e.p_init);
      QCOMPARE(s.paper_steps, steps[n - 1]);
      RewardTerms t;
      t.r_h = 0.5;
      t.r_f = 0.01;
      t.r_b = 1;
      t.r_s = 0.25;
      QVERIFY(std::abs(t.Total(s) - (e.w_h * 0.5 + e.w_f * 0.01 + e.w_b + e.w_s * 0.25)) < 1e-12);
    }
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, Stage(0));
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, Stage(5));
    // the training assist fades out by the end of stage 2; stages 3 and 4 train without it
    QVERIFY(Stage(1).assist_from > Stage(1).assist_to);
    QCOMPARE(Stage(2).assist_from, Stage(1).assist_to);
    QCOMPARE(Stage(2).assist_to, 0.0);
    for (int n : {3, 4}) QVERIFY(Stage(n).assist_from == 0 && Stage(n).assist_to == 0);
  }

  // The training assist (SimConfig::assist) holds the open-loop walker up for longer: under
  // whole-body position control, over eight start phases, at least 1.5 times the upright time
  // (measured: 2.1 s against 1.1 s).
  void assistHoldsThePelvisUp() {
    const auto upright = [](double strength) {
      SimConfig c;
      c.assist.strength = strength;
      ExoSimulation sim(c, test::WalkingGait());
      double total = 0;
      for (int k = 0; k < 8; ++k) {
        sim.Reset(k / 8.0);
        JointTargets t;
        for (int i = 0; i < 250 && !sim.Fallen(); ++i) {
          ReferenceTargets(sim.Reference(), &t);
          sim.Step(t);
        }
        total += sim.Time();
      }
      return total / 8;
    };
    const double off = upright(0.0), on = upright(0.5);
    QVERIFY2(on > 1.5 * off, qPrintable(QString("%1 s with the assist, %2 s without").arg(on).arg(off)));
    SimConfig bad;
    bad.assist.strength = 1.5;
    try {
      bad.Validate();
      QFAIL("strength 1.5 accepted");
    } catch (const std::invalid_argument& e) {
      QVERIFY2(std::string(e.what()).find("assist.strength") != std::string::npos, e.what());
    }
  }

  // The environment reads the assist strength at every reset (the trainer changes it between
  // iterations): a reset at strength 0.5 walks like the simulation configured with 0.5.
  void environmentTakesTheAssistAtReset() {
    double strength = 0.0;
    ExoEnvironmentConfig c = Config(1);
    c.assist_strength = [&strength] { return strength; };
    ExoEnvironment env(c, test::WalkingGait());
    const auto run = [&env] {
      Obs o;
      Act zero{};
      env.Reset(3, o.data());
      int steps = 0;
      while (steps < 250 && !env.Step(zero.data(), o.data()).terminated) ++steps;
      return steps;
    };
    const int without = run();
    strength = 0.5;
    const int with = run();
    QVERIFY2(with > without, qPrintable(QString("%1 steps with, %2 without").arg(with).arg(without)));
    strength = 0.0;
    QCOMPARE(run(), without);
  }

  void stageSetsTheFloorFriction_data() {
    QTest::addColumn<int>("stage");
    QTest::addColumn<double>("friction");
    QTest::newRow("1") << 1 << 1.0;
    QTest::newRow("3") << 3 << 1.7;
    QTest::newRow("4") << 4 << 1.7;
  }
  void stageSetsTheFloorFriction() {
    QFETCH(int, stage);
    QFETCH(double, friction);
    ExoEnvironmentConfig c = Config(stage);
    c.sim.friction = 0.5;  // the stage overrides it
    ExoEnvironment env(c, test::WalkingGait());
    const mjModel* m = env.Simulation().Model();
    QCOMPARE(m->geom_friction[3 * mj_name2id(m, mjOBJ_GEOM, "floor")], friction);
  }

  void terminatesOnAFall() {
    ExoEnvironment env(Config(), test::WalkingGait());
    Obs o;
    env.Reset(2, o.data());
    const Act zero{};
    int steps = 0;
    StepResult r;
    do {
      r = env.Step(zero.data(), o.data());
      ++steps;
      QVERIFY(!r.truncated);
    } while (!r.terminated && steps < 1000);
    // position control of the reference falls within seconds: terminal, not truncated
    QVERIFY2(r.terminated, "did not fall in 20 s");
    QVERIFY(env.Simulation().Fallen());
    QVERIFY(steps < 250);
    QVERIFY(std::isfinite(r.reward));
  }

  void truncatesAtTheEpisodeLength() {
    ExoEnvironmentConfig c = Config();
    c.episode_seconds = 0.2;  // 10 control steps
    ExoEnvironment env(c, test::StandingGait(test::kQuietStanceLean));
    Obs o;
    env.Reset(1, o.data());
    const Act zero{};
    for (int i = 1; i <= 10; ++i) {
      const StepResult r = env.Step(zero.data(), o.data());
      QVERIFY(!r.terminated);
      QCOMPARE(r.truncated, i == 10);
    }
  }

  // training only: a walking heading (the pelvis yaw, low-passed) beyond its limit, or a walking
  // speed below its floor, ends the episode as a fall does. The heading starts at the reset's
  // pelvis yaw (0.3 rad here), the speed at the reference's (0: it stands).
  void courseEndsTheEpisode_data() {
    QTest::addColumn<double>("heading_limit");
    QTest::addColumn<double>("min_speed");
    QTest::addColumn<bool>("ends");
    QTest::newRow("off") << 0.0 << 0.0 << false;
    QTest::newRow("heading within") << 0.4 << 0.0 << false;
    QTest::newRow("heading beyond") << 0.2 << 0.0 << true;
    QTest::newRow("too slow") << 0.0 << 0.3 << true;
  }
  void courseEndsTheEpisode() {
    QFETCH(double, heading_limit);
    QFETCH(double, min_speed);
    QFETCH(bool, ends);
    std::vector<GaitFrame> frames = test::StandingGait(test::kQuietStanceLean)->Frames();
    for (GaitFrame& f : frames) f.root_quat = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
    ExoEnvironmentConfig c = Config();
    c.heading_limit_rad = heading_limit;
    c.min_speed_mps = min_speed;
    ExoEnvironment env(c, std::make_shared<const ReferenceGait>(frames, 1.0));
    Obs o;
    env.Reset(1, o.data());
    const Act zero{};
    QCOMPARE(env.Step(zero.data(), o.data()).terminated, ends);
    QVERIFY(!env.Simulation().Fallen());
  }

  // --speed-limit: the episode ends, as a fall does, once an exo joint's measured speed is above
  // the limit after a step; just below the speed the first step reaches it ends, just above not
  void speedLimitEndsTheEpisode() {
    const Act zero{};
    Obs o;
    ExoEnvironment free(Config(), test::WalkingGait());
    free.Reset(3, o.data());
    QVERIFY(!free.Step(zero.data(), o.data()).terminated);
    RobotState s;
    free.Simulation().FillState(&s);
    double fastest = 0;
    for (std::size_t j : kExoJointIndex) fastest = std::max(fastest, std::abs(s.qd[j]));
    QVERIFY2(fastest > 0.1, qPrintable(QString::number(fastest)));
    for (const auto& [limit, ends] : {std::pair{fastest - 0.01, true}, std::pair{fastest + 0.01, false}}) {
      ExoEnvironmentConfig c = Config();
      c.exo_speed_limit_rad_s = limit;
      ExoEnvironment env(c, test::WalkingGait());
      env.Reset(3, o.data());
      QCOMPARE(env.Step(zero.data(), o.data()).terminated, ends);
      QVERIFY(!env.Simulation().Fallen());
    }
  }

  // position- and admittance-driven episodes: the exo joints follow the controller whatever the
  // policy commands for them; the policy's exo outputs are then the wearer's aim, felt through
  // the wearer's own torque only when the wearer has strength
  void controllerDrivenEpisodesTakeTheExoCommandsAsTheWearersAim() {
    Act zero{}, exo{}, wearer{};
    exo[kExoJointIndex[0]] = 1.0f;               // right hip target +kActionPositionScale
    exo[kJointCount + kExoJointIndex[2]] = 1.0f;  // right knee target velocity
    wearer[0] = 1.0f;                             // chest x
    // whether the two actions lead to different states
    const auto differs = [&](double position_share, double strength, const Act& other) {
      ExoEnvironmentConfig c = Config();
      c.position_share = position_share;
      c.sim.wearer.strength = strength;
      ExoEnvironment a(c, test::WalkingGait()), b(c, test::WalkingGait());
      Obs oa, ob;
      a.Reset(9, oa.data());
      b.Reset(9, ob.data());
      const ExoDriver expected = position_share == 1.0 ? ExoDriver::kPosition : ExoDriver::kBdmg;
      if (a.Driver() != expected) qFatal("share %g drew the wrong episode kind", position_share);
      for (int i = 0; i < 5; ++i) {
        a.Step(zero.data(), oa.data());
        b.Step(other.data(), ob.data());
      }
      return !Same(oa, ob);
    };
    QVERIFY(!differs(1.0, 0.0, exo));  // a passive wearer: the drives alone set the exo joints
    QVERIFY(differs(1.0, 1.0, exo));   // the wearer's own torque pulls toward its aim
    QVERIFY(differs(1.0, 0.0, wearer));
    QVERIFY(differs(0.0, 0.0, exo));
    // the shares: about 30 % and 30 % of 300 seeded episodes, the same episodes on every draw
    ExoEnvironmentConfig c = Config();
    c.position_share = 0.3;
    c.admittance_share = 0.3;
    ExoEnvironment env(c, test::WalkingGait());
    Obs o;
    int position = 0, admittance = 0;
    for (uint64_t seed = 1; seed <= 300; ++seed) {
      env.Reset(seed, o.data());
      position += env.Driver() == ExoDriver::kPosition ? 1 : 0;
      admittance += env.Driver() == ExoDriver::kAdmittance ? 1 : 0;
    }
    QVERIFY2(position > 65 && position < 115 && admittance > 65 && admittance < 115,
             qPrintable(QString("%1 %2").arg(position).arg(admittance)));
    env.Reset(7, o.data());
    const ExoDriver again = env.Driver();
    env.Reset(8, o.data());
    env.Reset(7, o.data());
    QCOMPARE(env.Driver(), again);
  }

  void nonFiniteActionsCountAsZero() {
    ExoEnvironment a(Config(), test::WalkingGait()), b(Config(), test::WalkingGait());
    Obs oa, ob;
    a.Reset(9, oa.data());
    b.Reset(9, ob.data());
    Act zero{}, bad{};
    bad[3] = std::numeric_limits<float>::quiet_NaN();
    bad[40] = std::numeric_limits<float>::infinity();
    for (int i = 0; i < 5; ++i) {
      a.Step(zero.data(), oa.data());
      b.Step(bad.data(), ob.data());
      QVERIFY(Same(oa, ob));
    }
  }

  void stageFourStartsInteractionForces() {
    ExoEnvironment env(Config(4), test::StandingGait(test::kQuietStanceLean));
    Obs o;
    env.Reset(21, o.data());
    const Act zero{};
    int starts = 0, inactive_steps = 0;
    bool was_active = false, reduced_r_s = false;
    for (int i = 0; i < 1000; ++i) {
      if (!env.Simulation().Interaction().Active()) ++inactive_steps;
      const StepResult r = env.Step(zero.data(), o.data());
      const bool active = env.Simulation().Interaction().Active();
      if (active && !was_active) ++starts;
      if (env.LastRewards().r_s < 1) reduced_r_s = true;
      was_active = active;
      if (r.terminated || r.truncated) {
        env.Reset(1000 + i, o.data());
        was_active = false;
      }
    }
    // 3 % per control step without a force: about 0.03 x inactive_steps starts
    const double expected = 0.03 * inactive_steps;
    qInfo("stage 4: %d interaction forces over %d force-free steps (expected ~%.0f)", starts, inactive_steps, expected);
    QVERIFY2(starts > 0.5 * expected && starts < 1.5 * expected, qPrintable(QString::number(starts)));
    QVERIFY(reduced_r_s);
  }

  void interactionMaxBoundsTheInitialForce() {
    // the largest force seen at the first step of each interaction, in quiet stance
    const auto largest_start = [](double interaction_max_n) {
      ExoEnvironmentConfig config = Config(4);
      config.interaction_max_n = interaction_max_n;
      ExoEnvironment env(config, test::StandingGait(test::kQuietStanceLean));
      Obs o;
      env.Reset(21, o.data());
      const Act zero{};
      double largest = 0;
      bool was_active = false;
      for (int i = 0; i < 1500; ++i) {
        const StepResult r = env.Step(zero.data(), o.data());
        const InteractionForceModel& f = env.Simulation().Interaction();
        if (f.Active() && !was_active) largest = std::max(largest, f.Magnitude());
        was_active = f.Active();
        if (r.terminated || r.truncated) {
          env.Reset(2000 + i, o.data());
          was_active = false;
        }
      }
      return largest;
    };
    const double bounded = largest_start(50), paper = largest_start(0);
    qInfo("largest initial strap force: %.1f N with --interaction-max 50, %.1f N without", bounded, paper);
    QVERIFY2(bounded > 30 && bounded <= 51, qPrintable(QString::number(bounded)));
    QVERIFY2(paper > 100, qPrintable(QString::number(paper)));
  }

  void yieldRewardFollowsTheForceDrop_data() {
    QTest::addColumn<ForceLeg>("leg");
    QTest::addColumn<double>("f_r");
    QTest::addColumn<double>("timeout_s");
    QTest::addColumn<bool>("walking");
    QTest::addColumn<bool>("timeout");
    // walking, the swing carries the thigh towards a forward aim until the wearer is satisfied;
    // standing, the held thigh stays short of its aim until the timeout
    QTest::newRow("swing satisfies") << ForceLeg::kRightThigh << 40.0 << 3.0 << true << false;
    QTest::newRow("standing times out") << ForceLeg::kLeftThigh << -120.0 << 0.5 << false << true;
  }
  void yieldRewardFollowsTheForceDrop() {
    QFETCH(ForceLeg, leg);
    QFETCH(double, f_r);
    QFETCH(double, timeout_s);
    QFETCH(bool, walking);
    QFETCH(bool, timeout);
    ExoEnvironmentConfig config = Config(1);  // no random interactions
    config.yield_shaping_n = 20;
    config.sim.force.timeout_s = timeout_s;
    ExoEnvironment env(config, walking ? test::WalkingGait() : test::StandingGait(test::kQuietStanceLean));
    Obs o;
    env.Reset(1, o.data());
    const Act zero{};
    for (int i = 0; i < 10; ++i) env.Step(zero.data(), o.data());
    InteractionForceModel& f = env.Simulation().Interaction();
    f.Start(env.Simulation().Data(), leg, f_r);
    const double start = f.Magnitude();
    double sum = 0, last_force = start;
    for (int i = 0; i < 250 && f.Active(); ++i) {
      const double before = f.Magnitude();
      const StepResult r = env.Step(zero.data(), o.data());
      const RewardTerms& t = env.LastRewards();
      if (f.Active() || f.LastEnd() != InteractionEnd::kTimeout) {
        QCOMPARE(t.r_y, (before - f.Magnitude()) / 20.0);
      } else {
        QCOMPARE(t.r_y, 0.0);  // a timeout is not the wearer satisfied
      }
      QCOMPARE(r.reward, t.Total(config.stage));
      sum += t.r_y;
      if (f.Active()) last_force = f.Magnitude();
    }
    QVERIFY(!f.Active());
    QCOMPARE(f.LastEnd() == InteractionEnd::kTimeout, timeout);
    const double expected = (start - (timeout ? last_force : 0.0)) / 20.0;
    qInfo("%.1f N start, ended with %.1f N: r_y sums to %.3f", start, last_force, sum);
    QVERIFY(std::abs(sum - expected) < 1e-9);
    // off by default: the paper's rewards
    ExoEnvironment paper(Config(1), test::StandingGait(test::kQuietStanceLean));
    paper.Reset(1, o.data());
    paper.Simulation().Interaction().Start(paper.Simulation().Data(), leg, f_r);
    paper.Step(zero.data(), o.data());
    QCOMPARE(paper.LastRewards().r_y, 0.0);
  }
};

QTEST_APPLESS_MAIN(EnvironmentTest)
#include "environment_test.moc"
