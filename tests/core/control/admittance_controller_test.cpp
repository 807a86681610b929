// AdmittanceController (paper §6.2 [29]): interaction torques by hand, the static deflection
// τ/K, position control without a force, no allocation in Compute, reset, and in the simulator
// a faster release of the strap force than position control.

#include <QtTest>
#include <cmath>
#include <numbers>
#include <random>

#include "core/control/admittance_controller.h"
#include "core/control/observation.h"
#include "core/sim/exo_simulation.h"
#include "core/sim/mujoco_handles.h"
#include "core/sim/protocol.h"
#include "core/sim/sim_backend.h"
#include "core/session/session_runner.h"
#include "tests/core/nn/allocation_counter.h"
#include "tests/core/sim/sim_test_support.h"

namespace exo {
namespace {

constexpr std::size_t kRH = 0, kLH = 1, kRK = 2, kLK = 3;  // ExoJoint indices

GaitState RandomReference(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  GaitState g;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    g.q[i] = u(rng);
    g.qd[i] = 3 * u(rng);
  }
  return g;
}

// a thin SampleSink keeping the samples (storage reserved up front)
class Recorder final : public SampleSink {
 public:
  explicit Recorder(std::size_t n) { samples.reserve(n); }
  bool PushSample(const Sample& s) noexcept override {
    if (samples.size() == samples.capacity()) return false;
    samples.push_back(s);
    return true;
  }
  bool PushEvent(const SessionEvent&) noexcept override { return true; }
  std::vector<Sample> samples;
};

struct ForceRun {
  bool fell = false;
  double start = -1, peak = 0, peak_time = -1, below = -1;
  double fell_at = -1;
};

// runs the compliance check (40 N on the right thigh at 2 s) and measures peak -> 10 N
ForceRun RunComplianceCheck(Controller& controller, std::shared_ptr<const ReferenceGait> gait,
                            double bws) {
  SimConfig sc;
  sc.body_weight_support = bws;
  // a passive wearer (strength 0): the controller alone answers the strap; the wearer's own
  // torque toward its reference pose would hold the hip against the strap whatever it does
  sc.wearer.strength = 0;
  auto sim = std::make_unique<ExoSimulation>(sc, gait);
  sim->SetProtocol(Protocol::Load(std::string(EXO_RESOURCE_DIR) + "/protocols/compliance_check.json"), 1);
  SimBackend backend(std::move(sim), 0.0);
  ReferenceWearer wearer;
  SessionConfig config;
  config.duration_s = 5;
  Recorder rec(400);
  SessionRunner runner(config, backend, wearer, controller, gait, {&rec}, nullptr);
  runner.Run();
  ForceRun r;
  for (const Sample& s : rec.samples) {
    if (s.flags & kSampleFallen && r.fell_at < 0) r.fell_at = s.time_s;
    if (r.start < 0 && (s.flags & kSamplePerturbed)) r.start = s.time_s;
    if (r.start >= 0 && s.force_n > r.peak) {
      r.peak = s.force_n;
      r.peak_time = s.time_s;
    }
  }
  for (const Sample& s : rec.samples) {
    if (r.peak_time >= 0 && s.time_s > r.peak_time && s.force_n < 10.0) {
      r.below = s.time_s;
      break;
    }
  }
  r.fell = backend.Simulation().Fallen();
  return r;
}

}  // namespace

class AdmittanceControllerTest : public QObject {
  Q_OBJECT

 private slots:
  void rejectsBadParameters() {
    AdmittanceParams p;
    p.stiffness = 0;
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, AdmittanceController{p});
    p = {};
    p.damping = std::nan("");
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, AdmittanceController{p});
  }

  // torque = p_z F_x - p_x F_z with p = (-r sin θ, -r cos θ), computed here by hand
  void interactionTorques() {
    RobotState s;
    s.q[kExoJointIndex[kLH]] = -0.3;  // left hip flexed 0.3 rad
    s.q[kExoJointIndex[kLK]] = 0.5;
    s.force_local = Eigen::Vector3d(-30, 0, -5);
    s.force_leg = ForceLeg::kLeftThigh;
    AdmittanceParams p;
    auto tau = InteractionTorques(s, p);
    const double px = -0.24 * std::sin(-0.3), pz = -0.24 * std::cos(-0.3);
    QCOMPARE(tau[kLH], pz * -30 - px * -5);
    QVERIFY(tau[kLH] > 0);  // pushes the raised thigh back (extension, hip_y > 0)
    QCOMPARE(tau[kLK], 0.0);
    QCOMPARE(tau[kRH], 0.0);
    QCOMPARE(tau[kRK], 0.0);

    s.force_leg = ForceLeg::kLeftShank;
    tau = InteractionTorques(s, p);
    const double kx = -0.19 * std::sin(0.5), kz = -0.19 * std::cos(0.5);
    const double knee = kz * -30 - kx * -5;
    QCOMPARE(tau[kLK], knee);
    QCOMPARE(tau[kLH], knee - 0.42 * -30);  // shank centre at (kx, kz - L) from the hip
    QCOMPARE(tau[kRH], 0.0);

    s.force_leg = ForceLeg::kNone;
    tau = InteractionTorques(s, p);
    for (double t : tau) QCOMPARE(t, 0.0);
  }

  void staticDeflection_data() {
    QTest::addColumn<int>("leg");
    QTest::addColumn<int>("joint");
    QTest::addColumn<double>("fx");
    QTest::newRow("right thigh, forward") << 0 << int(kRH) << 20.0;
    QTest::newRow("left thigh, backward") << 1 << int(kLH) << -35.0;
    QTest::newRow("right shank") << 2 << int(kRK) << 15.0;
    QTest::newRow("left shank") << 3 << int(kLK) << -25.0;
  }
  // a constant torque settles at θ_a = τ / K on the loaded joints, 0 elsewhere
  void staticDeflection() {
    QFETCH(int, leg);
    QFETCH(int, joint);
    QFETCH(double, fx);
    AdmittanceController c;
    RobotState s;  // q = 0: the torque is -r F_x
    s.force_leg = static_cast<ForceLeg>(leg);
    s.force_local = Eigen::Vector3d(fx, 0, 0);
    const auto tau = InteractionTorques(s, c.Params());
    GaitState ref;
    std::array<float, kObservationSize> obs{};
    JointTargets t;
    uint32_t flags = 1;
    for (int i = 0; i < 500; ++i) {  // 10 s at 50 Hz
      const ControlInput in{s, ref, 0.0, obs.data(), 0.02};
      QCOMPARE(c.Compute(in, &t, &flags), ControlStatus::kOk);
    }
    QCOMPARE(flags, 0u);
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      const double expected = tau[e] / c.Params().stiffness;
      QVERIFY2(std::abs(c.Offset()[e] - expected) < 1e-6,
               qPrintable(QString("joint %1: offset %2, tau/K %3").arg(e).arg(c.Offset()[e]).arg(expected)));
      QVERIFY(std::abs(t.q[kExoJointIndex[e]] - expected) < 1e-6);
    }
    QVERIFY(std::abs(c.Offset()[joint]) > 0.01);
    // half-way within ~0.5 s: the response the header promises
    AdmittanceController fresh;
    for (int i = 0; i < 25; ++i) {
      const ControlInput in{s, ref, 0.0, obs.data(), 0.02};
      fresh.Compute(in, &t, &flags);
    }
    QVERIFY(std::abs(fresh.Offset()[joint]) > 0.5 * std::abs(tau[joint] / fresh.Params().stiffness));
    // Reset clears the state
    fresh.Reset();
    for (double v : fresh.Offset()) QCOMPARE(v, 0.0);
    for (double v : fresh.OffsetVelocity()) QCOMPARE(v, 0.0);
  }

  void clampsTheOffset() {
    AdmittanceController c;
    RobotState s;
    s.force_leg = ForceLeg::kRightThigh;
    s.force_local = Eigen::Vector3d(-1000, 0, 0);  // 240 N m / 50 = 4.8 rad without the clamp
    GaitState ref;
    std::array<float, kObservationSize> obs{};
    JointTargets t;
    uint32_t flags = 0;
    for (int i = 0; i < 200; ++i) {
      c.Compute(ControlInput{s, ref, 0.0, obs.data(), 0.02}, &t, &flags);
    }
    QCOMPARE(c.Offset()[kRH], c.Params().max_offset_rad);
  }

  void nonFiniteForceHolds() {
    AdmittanceController c;
    RobotState s;
    s.force_leg = ForceLeg::kLeftThigh;
    s.force_local = Eigen::Vector3d(std::nan(""), 0, 0);
    GaitState ref;
    std::array<float, kObservationSize> obs{};
    JointTargets t;
    uint32_t flags = 0;
    QCOMPARE(c.Compute(ControlInput{s, ref, 0.0, obs.data(), 0.02}, &t, &flags), ControlStatus::kHold);
    for (double v : c.Offset()) QCOMPARE(v, 0.0);
  }

  // without a force the command is position control's, exactly, on all 30 joints
  void noForceIsPositionControl() {
    std::mt19937 rng(7);
    AdmittanceController admittance;
    PositionController position;
    std::array<float, kObservationSize> obs{};
    for (int i = 0; i < 200; ++i) {
      RobotState s;
      for (std::size_t j = 0; j < kJointCount; ++j) s.q[j] = 0.01 * i;
      const GaitState ref = RandomReference(rng);
      JointTargets a, b;
      for (std::size_t j = 0; j < kJointCount; ++j) a.q[j] = b.q[j] = 0.5 - 0.001 * j;  // wearer
      uint32_t fa = 9, fb = 9;
      const ControlInput in{s, ref, 0.3, obs.data(), 0.02};
      QCOMPARE(admittance.Compute(in, &a, &fa), ControlStatus::kOk);
      QCOMPARE(position.Compute(in, &b, &fb), ControlStatus::kOk);
      QCOMPARE(fa, fb);
      for (std::size_t j = 0; j < kJointCount; ++j) {
        QCOMPARE(a.q[j], b.q[j]);
        QCOMPARE(a.qd[j], b.qd[j]);
      }
    }
  }

  // the other leg stays under position control while one leg is loaded
  void otherLegIsPositionControl() {
    AdmittanceController c;
    RobotState s;
    s.force_leg = ForceLeg::kRightShank;
    s.force_local = Eigen::Vector3d(40, 0, 10);
    std::mt19937 rng(3);
    const GaitState ref = RandomReference(rng);
    std::array<float, kObservationSize> obs{};
    JointTargets t;
    uint32_t flags = 0;
    for (int i = 0; i < 50; ++i) c.Compute(ControlInput{s, ref, 0.0, obs.data(), 0.02}, &t, &flags);
    QCOMPARE(t.q[kExoJointIndex[kLH]], ref.q[kExoJointIndex[kLH]]);
    QCOMPARE(t.q[kExoJointIndex[kLK]], ref.q[kExoJointIndex[kLK]]);
    QCOMPARE(t.qd[kExoJointIndex[kLK]], ref.qd[kExoJointIndex[kLK]]);
    QVERIFY(t.q[kExoJointIndex[kRK]] != ref.q[kExoJointIndex[kRK]]);
    QVERIFY(t.q[kExoJointIndex[kRH]] != ref.q[kExoJointIndex[kRH]]);
  }

  void computeDoesNotAllocate() {
    AdmittanceController c;
    RobotState s;
    s.force_leg = ForceLeg::kLeftShank;
    s.force_local = Eigen::Vector3d(30, 0, -20);
    GaitState ref;
    std::array<float, kObservationSize> obs{};
    JointTargets t;
    uint32_t flags = 0;
    long allocations = 0;
    {
      test::AllocationScope scope;
      for (int i = 0; i < 1000; ++i) {
        s.force_leg = static_cast<ForceLeg>(i % 5 - 1);
        c.Compute(ControlInput{s, ref, 0.0, obs.data(), 0.02}, &t, &flags);
      }
      allocations = scope.count();
    }
    QCOMPARE(allocations, 0L);
    // the counter works: a vector allocates
    test::AllocationScope scope;
    std::vector<double> v(10);
    QVERIFY(scope.count() > 0);
  }

  // §5.3 compliance check in MuJoCo (resources/protocols/compliance_check.json: 40 N forward on
  // the right thigh at 2 s). The walking wearer (reference PD, whole-body position control)
  // falls after ~0.8 s whatever the body-weight support (0-50 %) or start phase, before the
  // force fires: the walking run is reported, the comparison is made in quiet stance, where
  // position control keeps the strap loaded (measured: > 10 N until the 3 s timeout, and the
  // stance is lost at ~4.5 s) while admittance yields to it within ~0.25 s.
  void releasesTheStrapForceFasterThanPositionControl() {
    {
      PositionController position;
      const ForceRun walk = RunComplianceCheck(position, test::WalkingGait(), 0.4);
      qInfo("walking, 40 %% body-weight support: fell %d at %.2f s, perturbation at %.2f s",
            walk.fell, walk.fell_at, walk.start);
    }
    PositionController position;
    AdmittanceController admittance;
    const auto stance = test::StandingGait(test::kQuietStanceLean);
    const ForceRun p = RunComplianceCheck(position, stance, 0.0);
    const ForceRun a = RunComplianceCheck(admittance, stance, 0.0);
    const QString text = QString("position: start %1 s, peak %2 N at %3 s, below 10 N at %4 s, fell at %5 s; "
                                 "admittance: start %6 s, peak %7 N at %8 s, below 10 N at %9 s, fell at %10 s "
                                 "(-1: never)")
                             .arg(p.start).arg(p.peak).arg(p.peak_time).arg(p.below).arg(p.fell_at)
                             .arg(a.start).arg(a.peak).arg(a.peak_time).arg(a.below).arg(a.fell_at);
    qInfo("quiet stance: %s", qPrintable(text));
    // position control may lose the stance against the strap (it never yields): that is its
    // result, not a failure of the test; admittance must keep it
    QVERIFY2(!a.fell, qPrintable(text));
    QVERIFY2(p.start > 1.9 && a.start > 1.9, qPrintable("the perturbation did not fire: " + text));
    QVERIFY2(a.below > 0, qPrintable("admittance never brought the force below 10 N: " + text));
    const double p_time = p.below > 0 ? p.below - p.peak_time : 1e9;  // never: infinitely slow
    QVERIFY2(a.below - a.peak_time < p_time, qPrintable(text));
    QVERIFY2(a.below - a.peak_time < 0.6, qPrintable(text));
  }
};

}  // namespace exo

QTEST_GUILESS_MAIN(exo::AdmittanceControllerTest)
#include "admittance_controller_test.moc"
