// InteractionForceModel against paper §5.2 computed by hand on the shipped model
// (DESIGN.md "Interaction force"; project convention: x = -r sin(theta), z = -r cos(theta)).
#include <QtTest>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/sim/exo_simulation.h"
#include "core/sim/interaction_force.h"
#include "core/sim/mujoco_handles.h"
#include "core/sim/sim_backend.h"
#include "tests/core/sim/sim_test_support.h"

using namespace exo;

Q_DECLARE_METATYPE(ForceLeg)

namespace {

constexpr double kK = 4000;  // strap stiffness, N/m

struct Arc {
  double r, theta_xmin, theta_xmax;
  const char* joint;
};
// §5.2's parameters in this project's convention: thigh x_min at theta = 1 (extended), x_max at
// -1.57 (flexed); shank x_min at 1.57 (flexed), x_max at 0 (straight)
Arc ArcOf(ForceLeg leg) {
  switch (leg) {
    case ForceLeg::kRightThigh: return {0.24, 1.0, -1.57, "right_hip_y"};
    case ForceLeg::kLeftThigh: return {0.24, 1.0, -1.57, "left_hip_y"};
    case ForceLeg::kRightShank: return {0.19, 1.57, 0.0, "right_knee_y"};
    default: return {0.19, 1.57, 0.0, "left_knee_y"};
  }
}

// the shipped model in the air, pelvis pitched and yawed (the joint frame must not care), all
// joints neutral except `joint` = theta; hip angle -0.4 when posing a shank (its parent moves)
struct Pose {
  MjModelPtr m = LoadModel(DefaultModelPath());
  MjDataPtr d = MakeData(m.get());
  Eigen::Quaterniond pelvis = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(-0.25, Eigen::Vector3d::UnitY());
  void Set(const char* joint, double theta) {
    mj_resetData(m.get(), d.get());
    d->qpos[2] = 1.5;
    d->qpos[3] = pelvis.w();
    d->qpos[4] = pelvis.x();
    d->qpos[5] = pelvis.y();
    d->qpos[6] = pelvis.z();
    const std::string j(joint);
    if (j.find("knee") != std::string::npos) {
      const std::string hip = j.substr(0, j.find('_')) + "_hip_y";
      d->qpos[m->jnt_qposadr[mj_name2id(m.get(), mjOBJ_JOINT, hip.c_str())]] = -0.4;
    }
    Move(joint, theta);
  }
  void Move(const char* joint, double theta) {
    d->qpos[m->jnt_qposadr[mj_name2id(m.get(), mjOBJ_JOINT, joint)]] = theta;
    mj_kinematics(m.get(), d.get());
  }
};

// hand computation of §5.2's initialisation
struct Expected {
  double x, z, f_xmin, f_xmax, f_x, x_aim, z_aim, f_z;
};
Expected Initialise(const Arc& a, double theta, double f_r) {
  Expected e;
  e.x = -a.r * std::sin(theta);
  e.z = -a.r * std::cos(theta);
  e.f_xmax = kK * (-a.r * std::sin(a.theta_xmax) - e.x);
  e.f_xmin = kK * (-a.r * std::sin(a.theta_xmin) - e.x);
  e.f_x = f_r < e.f_xmin ? e.f_xmin : (f_r > e.f_xmax ? e.f_xmax : f_r);
  e.x_aim = e.x + e.f_x / kK;
  e.z_aim = -std::sqrt(a.r * a.r - e.x_aim * e.x_aim);
  e.f_z = kK * (e.z_aim - e.z);
  return e;
}

QString Num(double v) { return QString::number(v, 'g', 10); }

}  // namespace

class InteractionForceTest : public QObject {
  Q_OBJECT
 private slots:
  void segmentCentreInTheJointFrame_data() {
    QTest::addColumn<ForceLeg>("leg");
    QTest::addColumn<double>("theta");
    QTest::newRow("right thigh flexed") << ForceLeg::kRightThigh << -0.6;
    QTest::newRow("left thigh extended") << ForceLeg::kLeftThigh << 0.3;
    QTest::newRow("right shank flexed") << ForceLeg::kRightShank << 0.9;
    QTest::newRow("left shank straight") << ForceLeg::kLeftShank << 0.0;
  }
  void segmentCentreInTheJointFrame() {
    QFETCH(ForceLeg, leg);
    QFETCH(double, theta);
    Pose pose;
    InteractionForceModel f(pose.m.get());
    const Arc a = ArcOf(leg);
    pose.Set(a.joint, theta);
    const Eigen::Vector2d p = f.SegmentCentre(pose.d.get(), leg);
    QVERIFY2(std::abs(p.x() + a.r * std::sin(theta)) < 1e-9, qPrintable(Num(p.x())));
    QVERIFY2(std::abs(p.y() + a.r * std::cos(theta)) < 1e-9, qPrintable(Num(p.y())));
    // the arc's tangent towards increasing local x, in world: R_parent (cos, 0, -sin)
    const int parent = pose.m->body_parentid[mj_name2id(pose.m.get(), mjOBJ_BODY,
        leg == ForceLeg::kRightThigh ? "right_thigh" : leg == ForceLeg::kLeftThigh ? "left_thigh"
        : leg == ForceLeg::kRightShank ? "right_shank" : "left_shank")];
    const Eigen::Matrix3d rot =
        Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(pose.d->xmat + 9 * parent);
    const Eigen::Vector3d tangent = rot * Eigen::Vector3d(std::cos(theta), 0, -std::sin(theta));
    QVERIFY((f.ArcTangentWorld(pose.d.get(), leg) - tangent).norm() < 1e-9);
  }

  void startClipsAndAimsOnTheArc_data() {
    QTest::addColumn<ForceLeg>("leg");
    QTest::addColumn<double>("theta");
    QTest::addColumn<double>("f_r");
    QTest::addColumn<int>("clip");  // -1 clipped to F_xmin, 0 inside, +1 clipped to F_xmax
    // thigh at 0.3 rad extension: F_xmin = k(-0.24 sin 1 + 0.24 sin 0.3) = -524 N,
    // F_xmax = k(0.24 sin 1.57 + 0.24 sin 0.3) = 1244 N
    QTest::newRow("thigh inside +") << ForceLeg::kRightThigh << 0.3 << 60.0 << 0;
    QTest::newRow("thigh inside -") << ForceLeg::kLeftThigh << 0.3 << -250.0 << 0;
    QTest::newRow("thigh below") << ForceLeg::kRightThigh << 0.3 << -900.0 << -1;
    QTest::newRow("thigh above") << ForceLeg::kLeftThigh << 0.3 << 1500.0 << 1;
    QTest::newRow("thigh flexed inside") << ForceLeg::kRightThigh << -0.5 << -200.0 << 0;
    QTest::newRow("thigh flexed above") << ForceLeg::kRightThigh << -0.5 << 600.0 << 1;
    // shank at 0.5 rad flexion: F_xmin = k(-0.19 sin 1.57 + 0.19 sin 0.5) = -396 N,
    // F_xmax = k(0 + 0.19 sin 0.5) = 364 N
    QTest::newRow("shank inside +") << ForceLeg::kRightShank << 0.5 << 40.0 << 0;
    QTest::newRow("shank inside -") << ForceLeg::kLeftShank << 0.5 << -60.0 << 0;
    QTest::newRow("shank below") << ForceLeg::kLeftShank << 0.5 << -500.0 << -1;
    QTest::newRow("shank above") << ForceLeg::kRightShank << 0.5 << 500.0 << 1;
    QTest::newRow("straight shank above") << ForceLeg::kLeftShank << 0.0 << 20.0 << 1;  // F_xmax = 0
  }
  void startClipsAndAimsOnTheArc() {
    QFETCH(ForceLeg, leg);
    QFETCH(double, theta);
    QFETCH(double, f_r);
    QFETCH(int, clip);
    Pose pose;
    InteractionForceModel f(pose.m.get());
    const Arc a = ArcOf(leg);
    pose.Set(a.joint, theta);
    const Expected e = Initialise(a, theta, f_r);
    QCOMPARE(e.f_x == e.f_xmin ? -1 : (e.f_x == e.f_xmax ? 1 : 0), clip);  // the row is what it says
    const double f_x = f.Start(pose.d.get(), leg, f_r);
    QVERIFY2(std::abs(f_x - e.f_x) < 1e-6, qPrintable(QString("F_x %1, expected %2").arg(Num(f_x), Num(e.f_x))));
    QVERIFY(f.Active());
    QCOMPARE(f.Leg(), leg);
    const Eigen::Vector3d local = f.LocalForce();
    QVERIFY2(std::abs(local.x() - e.f_x) < 1e-6, qPrintable(Num(local.x())));
    QCOMPARE(local.y(), 0.0);
    QVERIFY2(std::abs(local.z() - e.f_z) < 1e-6, qPrintable(QString("F_z %1, expected %2").arg(Num(local.z()), Num(e.f_z))));
    QVERIFY(std::abs(f.Magnitude() - std::hypot(e.f_x, e.f_z)) < 1e-6);
    const bool thigh = leg == ForceLeg::kRightThigh || leg == ForceLeg::kLeftThigh;
    QCOMPARE(f.FMax(), thigh ? 300.0 : 65.0);
    // the aim lies on the arc: moving the segment there leaves no force
    pose.Move(a.joint, -std::asin(e.x_aim / a.r));
    const Eigen::Vector2d at = f.SegmentCentre(pose.d.get(), leg);
    QVERIFY(std::abs(at.x() - e.x_aim) < 1e-9 && std::abs(at.y() - e.z_aim) < 1e-9);
  }

  void updateFollowsTheSegment() {
    Pose pose;
    InteractionForceModel f(pose.m.get());
    const Arc a = ArcOf(ForceLeg::kRightThigh);
    pose.Set(a.joint, -0.15);  // Experiment 1: right hip flexed 0.15 rad
    const Expected e = Initialise(a, -0.15, -60);
    f.Start(pose.d.get(), ForceLeg::kRightThigh, -60);
    // the thigh moves on to 0.25 rad flexion; the aim stays where it was set
    for (double theta : {-0.2, -0.25}) {
      pose.Move(a.joint, theta);
      f.Update(pose.d.get(), 0.02);
      const double x = -a.r * std::sin(theta), z = -a.r * std::cos(theta);
      QVERIFY(f.Active());
      QVERIFY2(std::abs(f.LocalForce().x() - kK * (e.x_aim - x)) < 1e-6, qPrintable(Num(f.LocalForce().x())));
      QVERIFY2(std::abs(f.LocalForce().z() - kK * (e.z_aim - z)) < 1e-6, qPrintable(Num(f.LocalForce().z())));
      QCOMPARE(f.LocalForce().y(), 0.0);
    }
    QVERIFY(f.Magnitude() > 60);  // moved away from the aim: the strap pulls harder
  }

  void saturatesAtFMax_data() {
    QTest::addColumn<int>("leg");
    QTest::addColumn<double>("f_max");
    QTest::newRow("right shank") << int(ForceLeg::kRightShank) << 65.0;
    QTest::newRow("left thigh") << int(ForceLeg::kLeftThigh) << 300.0;
  }
  void saturatesAtFMax() {
    QFETCH(int, leg);
    QFETCH(double, f_max);
    Pose pose;
    InteractionForceModel f(pose.m.get());
    const auto l = static_cast<ForceLeg>(leg);
    const Arc a = ArcOf(l);
    const double start = l == ForceLeg::kLeftThigh ? -0.2 : 0.6;
    pose.Set(a.joint, start);
    f.Start(pose.d.get(), l, -0.5 * f_max);
    // F_x < 0 puts the aim at larger theta; the walk swings the segment 0.6 rad the other way:
    // the strap law alone would give k * 0.6 r >> f_max
    pose.Move(a.joint, start - 0.6);
    f.Update(pose.d.get(), 0.02);
    QVERIFY(f.Active());
    QVERIFY2(std::abs(f.Magnitude() - f_max) < 1e-9, qPrintable(Num(f.Magnitude())));
    // still pointing from the segment towards the aim
    const Eigen::Vector2d p = f.SegmentCentre(pose.d.get(), l);
    pose.Move(a.joint, start);
    const Eigen::Vector2d towards_aim = f.SegmentCentre(pose.d.get(), l) - p;
    QVERIFY(Eigen::Vector2d(f.LocalForce().x(), f.LocalForce().z()).dot(towards_aim) > 0);
  }

  void releaseBelowFMin_data() {
    QTest::addColumn<double>("force");  // |F| left after the move, N
    QTest::addColumn<double>("side");   // -1 short of the aim, +1 beyond it
    QTest::addColumn<bool>("active");
    QTest::newRow("at the aim") << 0.0 << -1.0 << false;
    QTest::newRow("8 N short") << 8.0 << -1.0 << false;
    QTest::newRow("just below f_min, short") << 9.9 << -1.0 << false;
    QTest::newRow("just above f_min, short") << 10.1 << -1.0 << true;
    QTest::newRow("15 N short") << 15.0 << -1.0 << true;
    // passed through the aim between two steps: |F| went through 0 on the way
    QTest::newRow("just above f_min, beyond") << 10.1 << 1.0 << false;
    QTest::newRow("15 N beyond") << 15.0 << 1.0 << false;
    QTest::newRow("80 N beyond") << 80.0 << 1.0 << false;
  }
  void releaseBelowFMin() {
    QFETCH(double, force);
    QFETCH(double, side);
    QFETCH(bool, active);
    Pose pose;
    InteractionForceModel f(pose.m.get());
    const Arc a = ArcOf(ForceLeg::kLeftShank);
    pose.Set(a.joint, 0.6);
    const Expected e = Initialise(a, 0.6, -50);
    f.Start(pose.d.get(), ForceLeg::kLeftShank, -50);
    // a chord of |F|/k from the aim along the arc: 2 r sin(delta / 2) = |F| / k. F_x < 0 moves
    // the aim to smaller x, i.e. larger theta: short of it is below theta_aim, beyond it above
    const double theta_aim = -std::asin(e.x_aim / a.r);
    QVERIFY(theta_aim > 0.6);
    const double delta = 2 * std::asin(force / kK / (2 * a.r));
    pose.Move(a.joint, theta_aim + side * delta);
    f.Update(pose.d.get(), 0.02);
    QCOMPARE(f.Active(), active);
    if (active) {
      QVERIFY2(std::abs(f.Magnitude() - force) < 1e-6, qPrintable(Num(f.Magnitude())));
    } else {
      QCOMPARE(f.Magnitude(), 0.0);
      QCOMPARE(f.Leg(), ForceLeg::kNone);
      QVERIFY(f.LocalForce().isZero());
      QCOMPARE(f.EndedCount(), 1u);
      QCOMPARE(f.LastEnd(), side > 0 || force == 0.0 ? InteractionEnd::kAimReached : InteractionEnd::kBelowFMin);
    }
  }

  void releaseOnTimeout() {
    Pose pose;
    InteractionForceModel f(pose.m.get());
    QCOMPARE(f.Config().timeout_s, 3.0);
    const Arc a = ArcOf(ForceLeg::kRightThigh);
    pose.Set(a.joint, 0.2);
    f.Start(pose.d.get(), ForceLeg::kRightThigh, 100);  // the segment stays put: |F| remains
    const double initial = f.Magnitude();
    QVERIFY(initial >= 100);
    for (int i = 1; i <= 5; ++i) {
      f.Update(pose.d.get(), 0.5);
      QVERIFY2(f.Active(), qPrintable(QString("released after %1 s").arg(0.5 * i)));
      QVERIFY(std::abs(f.Magnitude() - initial) < 1e-6);
    }
    f.Update(pose.d.get(), 0.5);  // 3.0 s
    QVERIFY(!f.Active());
    QCOMPARE(f.LastEnd(), InteractionEnd::kTimeout);
    // a new interaction starts with a fresh clock
    f.Start(pose.d.get(), ForceLeg::kRightThigh, 100);
    f.Update(pose.d.get(), 2.9);
    QVERIFY(f.Active());
    f.Stop();
    QVERIFY(!f.Active());
    QCOMPARE(f.LastEnd(), InteractionEnd::kStopped);
    QCOMPARE(f.EndedCount(), 2u);
    f.Stop();  // nothing active: nothing ends
    QCOMPARE(f.EndedCount(), 2u);
    QCOMPARE(f.Start(pose.d.get(), ForceLeg::kNone, 100), 0.0);
    QVERIFY(!f.Active());
  }

  void applyAddsTheForceAtTheSegmentCentre() {
    Pose pose;
    InteractionForceModel f(pose.m.get());
    const Arc a = ArcOf(ForceLeg::kRightShank);
    pose.Set(a.joint, 0.7);
    f.Start(pose.d.get(), ForceLeg::kRightShank, 45);
    const mjModel* m = pose.m.get();
    mjData* d = pose.d.get();
    const int body = mj_name2id(m, mjOBJ_BODY, "right_shank");
    const int thigh = mj_name2id(m, mjOBJ_BODY, "right_thigh");
    const int site = mj_name2id(m, mjOBJ_SITE, "right_shank_centre");
    // something else already pushes the shank: Apply adds to it
    const double preload[6] = {1, -2, 3, -0.4, 0.5, -0.6};
    for (int k = 0; k < 6; ++k) d->xfrc_applied[6 * body + k] = preload[k];
    const Eigen::Vector3d world = f.Apply(d);
    // by hand: the local (F_x, 0, F_z) rotated by the thigh (the knee's parent frame)
    const Eigen::Matrix3d rot = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * thigh);
    const Eigen::Vector3d expected = rot * f.LocalForce();
    QVERIFY((world - expected).norm() < 1e-9);
    QVERIFY(std::abs(world.norm() - f.Magnitude()) < 1e-9);
    const Eigen::Vector3d arm = Eigen::Vector3d(d->site_xpos + 3 * site) - Eigen::Vector3d(d->xipos + 3 * body);
    QVERIFY(arm.norm() > 0.01);  // the centre is not the CoM: a torque must appear
    const Eigen::Vector3d torque = arm.cross(expected);
    for (int k = 0; k < 3; ++k) {
      QVERIFY2(std::abs(d->xfrc_applied[6 * body + k] - (preload[k] + expected[k])) < 1e-9, qPrintable(QString::number(k)));
      QVERIFY2(std::abs(d->xfrc_applied[6 * body + 3 + k] - (preload[3 + k] + torque[k])) < 1e-9,
               qPrintable(QString::number(k)));
    }
    // nothing else is touched
    for (int b = 0; b < m->nbody; ++b) {
      if (b == body) continue;
      for (int k = 0; k < 6; ++k) QCOMPARE(d->xfrc_applied[6 * b + k], 0.0);
    }
    // inactive: Apply adds nothing
    f.Stop();
    QVERIFY(f.Apply(d).isZero());
    QVERIFY(std::abs(d->xfrc_applied[6 * body] - (preload[0] + expected[0])) < 1e-12);
  }

  // a protocol's "interaction" event through ExoSimulation: the event direction picks the sign
  // of F_r along the arc (a backward force on the standing thigh: F_x < 0)
  void protocolEventStartsTheModelWithItsSign_data() {
    QTest::addColumn<double>("dir_x");
    QTest::newRow("backward") << -1.0;
    QTest::newRow("forward") << 1.0;
  }
  void protocolEventStartsTheModelWithItsSign() {
    QFETCH(double, dir_x);
    ExoSimulation sim(SimConfig{}, test::StandingGait());
    const std::string json = R"({"name": "strap", "events": [{"trigger": {"type": "time", "at_s": 0.2},
        "segment": "left_thigh", "kind": "interaction", "magnitude_n": 60, "direction": [)" +
                             std::to_string(dir_x) + R"(, 0, 0]}]})";
    sim.SetProtocol(Protocol::FromJson(json), 1);
    sim.Reset(0);
    while (sim.Time() < 0.19) sim.Step(test::ZeroTargets());
    QVERIFY(!sim.Interaction().Active());
    sim.Step(test::ZeroTargets());
    QVERIFY(sim.Interaction().Active());
    QCOMPARE(sim.Interaction().Leg(), ForceLeg::kLeftThigh);
    // after one control step the PD-held thigh has given way a little: about 60 N remain
    const double fx = sim.Interaction().LocalForce().x();
    QVERIFY2(fx * dir_x > 35 && fx * dir_x < 61, qPrintable(Num(fx)));
    RobotState s;
    sim.FillState(&s);
    QVERIFY(s.perturbed);
    QCOMPARE(s.force_leg, ForceLeg::kLeftThigh);
    QVERIFY(std::abs(s.force_n - sim.Interaction().Magnitude()) < 1e-12);
  }

  // an interaction that ends within its first tick (here below f_min at once; in the walk, a
  // thigh that swings through a near aim) still acted during that tick: its sample says so
  void interactionEndedWithinItsTickStillMarksItPerturbed() {
    ExoSimulation sim(SimConfig{}, test::StandingGait());
    sim.SetProtocol(Protocol::FromJson(R"({"name": "touch", "events": [{"trigger": {"type": "time",
        "at_s": 0.2}, "segment": "left_thigh", "kind": "interaction", "magnitude_n": 8,
        "direction": [1, 0, 0]}]})"), 1);
    sim.Reset(0);
    while (sim.Time() < 0.19) sim.Step(test::ZeroTargets());
    RobotState s;
    sim.FillState(&s);
    QVERIFY(!s.perturbed);
    sim.Step(test::ZeroTargets());
    QVERIFY(!sim.Interaction().Active());
    sim.FillState(&s);
    QVERIFY(s.perturbed);
    QCOMPARE(s.force_n, 0.0);
    sim.Step(test::ZeroTargets());
    sim.FillState(&s);
    QVERIFY(!s.perturbed);
  }

  // the session log gets both ends of an interaction that starts and ends within one tick
  void oneTickInteractionLogsItsStartAndEnd() {
    auto owned = std::make_unique<ExoSimulation>(SimConfig{}, test::StandingGait());
    owned->SetProtocol(Protocol::FromJson(R"({"name": "touch", "events": [{"trigger": {"type": "time",
        "at_s": 0.2}, "segment": "left_thigh", "kind": "interaction", "magnitude_n": 8,
        "direction": [1, 0, 0]}]})"), 1);
    SimBackend backend(std::move(owned), 0);
    std::vector<SessionEvent> events;
    SessionEvent buf[8];
    RobotState s;
    for (int k = 0; k < 20; ++k) {
      backend.Read(&s);
      backend.Apply(test::ZeroTargets());
      const std::size_t n = backend.TakeEvents(buf, 8);
      events.insert(events.end(), buf, buf + n);
    }
    QCOMPARE(events.size(), std::size_t{2});
    QCOMPARE(events[0].type, EventType::kPerturbationStart);
    QCOMPARE(events[1].type, EventType::kPerturbationEnd);
    QCOMPARE(events[1].time_s, events[0].time_s);
    QCOMPARE(QString(events[1].message.data()), QString("interaction force below f_min"));
  }
};

QTEST_APPLESS_MAIN(InteractionForceTest)
#include "interaction_force_test.moc"
