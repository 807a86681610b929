// Tests of core/control/optimal_gait_controller.h and recognizer_input.h: flags when the
// recognizer flags (imbalance, overload on thigh / shank tolerances), the corrected command
// inside §4.1's box, fallbacks (non-finite corrector → the BDMG command stands, non-finite BDMG
// → kHold), wrong models refused, no allocation in Compute, the recognizer inputs, and the
// session runner's events for flagged and corrected ticks.

#include "core/control/optimal_gait_controller.h"

#include <QtTest>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "core/control/observation.h"
#include "core/session/session_runner.h"
#include "tests/core/nn/allocation_counter.h"

namespace exo {
namespace {

using Kind = SupervisedModel::Kind;

// a single linear layer with zero weights: the output is the bias, whatever the input
std::shared_ptr<const SupervisedModel> ConstantModel(Kind kind, int inputs, std::vector<float> bias,
                                                     float scale = 1.0f) {
  const int outputs = static_cast<int>(bias.size());
  Mlp net(inputs, {outputs}, {Activation::kLinear});
  Eigen::VectorXf p = Eigen::VectorXf::Zero(net.NumParameters());
  for (int k = 0; k < outputs; ++k)
    p[net.layer(0).bias_offset + k] = bias[static_cast<std::size_t>(k)];
  net.SetParameters(p);
  return std::make_shared<const SupervisedModel>(kind, kRecognizerSpecVersion, std::move(net),
                                                 RunningNormalizer(inputs),
                                                 Eigen::VectorXf::Constant(outputs, scale));
}

// P(balanced) = sigmoid(l1 - l0)
std::shared_ptr<const SupervisedModel> Balance(bool balanced) {
  return ConstantModel(Kind::kBalance, kBalanceFeatureCount,
                       balanced ? std::vector<float>{0, 6} : std::vector<float>{6, 0});
}
std::shared_ptr<const SupervisedModel> Compliance(float force_n) {
  return ConstantModel(Kind::kCompliance, kComplianceFeatureCount, {force_n / 100.0f}, 100.0f);
}
std::shared_ptr<const SupervisedModel> Corrector(std::vector<float> delta) {
  return ConstantModel(Kind::kCorrector, kCorrectorFeatureCount, std::move(delta));
}

std::shared_ptr<BdmgPolicy> Policy(bool finite = true) {
  std::mt19937_64 rng(3);
  GaussianPolicy::Options o;
  o.hidden = {16};
  o.output_gain = 1.0f;
  GaussianPolicy policy(static_cast<int>(kObservationSize), static_cast<int>(kActionSize), o, rng);
  if (!finite) {
    Eigen::VectorXf p = policy.Parameters();
    p[p.size() - 61] = std::numeric_limits<float>::quiet_NaN();  // an output bias
    policy.SetParameters(p);
  }
  return std::make_shared<BdmgPolicy>(
      std::make_shared<const PolicyModel>(kObservationSpecVersion, std::move(policy),
                                          RunningNormalizer(static_cast<int>(kObservationSize))));
}

std::shared_ptr<const ReferenceGait> Gait() {
  static auto gait = std::make_shared<const ReferenceGait>(
      ReferenceGait::LoadDeepMimic(std::string(EXO_RESOURCE_DIR) + "/gait/humanoid3d_walk.txt"));
  return gait;
}

// a state near the reference at phase 0.3, pelvis turned by 90° and away from the origin
struct Tick {
  RobotState state;
  GaitState reference;
  std::vector<float> observation = std::vector<float>(kObservationSize);
  double phase = 0.3;
  Tick() {
    reference = Gait()->At(phase);
    state.q = reference.q;
    for (std::size_t e = 0; e < kExoJointCount; ++e) state.q[kExoJointIndex[e]] += 0.15;
    state.pelvis_pos = Eigen::Vector3d(5.0, 2.0, 0.9);
    state.pelvis_rot = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    state.zmp = Eigen::Vector2d(5.0, 2.1);  // 0.1 m to the left of the pelvis = ahead after yaw
    state.time_s = 1.0;
  }
  ControlInput Input() {
    BuildObservation(state, reference, phase, observation.data());
    return ControlInput{state, reference, phase, observation.data(), 0.02};
  }
};

JointTargets BdmgTargets(const std::shared_ptr<BdmgPolicy>& policy, Tick& tick) {
  BdmgController bdmg(policy);
  JointTargets t;
  uint32_t flags = 0;
  bdmg.Compute(tick.Input(), &t, &flags);
  return t;
}

// a backend that stays where it is: enough to run the session loop
class StillBackend final : public Backend {
 public:
  explicit StillBackend(const RobotState& s) : state_(s) {}
  std::string_view Name() const override { return "simulation"; }
  double ControlPeriod() const override { return 0.02; }
  bool SimulatesTime() const override { return true; }
  BackendStatus Read(RobotState* s) noexcept override {
    *s = state_;
    return BackendStatus::kOk;
  }
  BackendStatus Apply(const JointTargets&) noexcept override {
    state_.time_s += 0.02;
    return BackendStatus::kOk;
  }
  void Hold() noexcept override {}
  std::size_t TakeEvents(SessionEvent*, std::size_t) noexcept override { return 0; }

 private:
  RobotState state_;
};

class EventLog final : public SampleSink {
 public:
  bool PushSample(const Sample& s) noexcept override {
    samples.push_back(s);
    return true;
  }
  bool PushEvent(const SessionEvent& e) noexcept override {
    events.push_back(e);
    return true;
  }
  std::vector<Sample> samples;
  std::vector<SessionEvent> events;
};

}  // namespace

class OptimalGaitControllerTest : public QObject {
  Q_OBJECT

 private slots:
  void normalCommandPassesUnflagged() {
    auto policy = Policy();
    OptimalGaitController c(policy, Gait(), Balance(true), Compliance(0),
                            Corrector({0.1f, 0, 0, 0}));
    QCOMPARE(c.Name(), std::string_view("optimal"));
    Tick tick;
    JointTargets t;
    uint32_t flags = 99;
    QCOMPARE(c.Compute(tick.Input(), &t, &flags), ControlStatus::kOk);
    QCOMPARE(flags, 0u);
    QVERIFY(c.LastVerdict().p_balanced > 0.99);
    const JointTargets expected = BdmgTargets(Policy(), tick);
    for (std::size_t j : kExoJointIndex) {
      QCOMPARE(t.q[j], expected.q[j]);
      QCOMPARE(t.qd[j], expected.qd[j]);
    }
  }

  void flaggedImbalanceIsCorrectedInsideTheBox() {
    // the corrector puts every joint 40 % of the way from X to Y
    OptimalGaitController c(Policy(), Gait(), Balance(false), Compliance(0),
                            Corrector({0.4f, 0.4f, 0.4f, 0.4f}));
    Tick tick;
    JointTargets t;
    uint32_t flags = 0;
    QCOMPARE(c.Compute(tick.Input(), &t, &flags), ControlStatus::kOk);
    QCOMPARE(flags, uint32_t{kControlAbnormal | kControlCorrected});
    QVERIFY(c.LastVerdict().imbalance);
    QVERIFY(!c.LastVerdict().overload);
    const RecognizerInput& in = c.LastInput();
    const JointTargets bdmg = BdmgTargets(Policy(), tick);
    int moved_velocity = 0;
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      const std::size_t j = kExoJointIndex[e];
      const double x = in.command[e], y = in.nearest[e];
      QCOMPARE(x, bdmg.q[j]);
      const double share = 0.4f;  // the network's float output
      QVERIFY(std::abs(t.q[j] - (x + share * (y - x))) < 1e-9);
      QVERIFY(t.q[j] >= std::min(x, y) && t.q[j] <= std::max(x, y));
      // the velocity target lies as far between the BDMG's and Y's as Z between X and Y
      const double qd = bdmg.qd[j] + share * (in.nearest_qd[e] - bdmg.qd[j]);
      QVERIFY2(std::abs(t.qd[j] - qd) < 1e-9, qPrintable(QString::number(t.qd[j])));
      moved_velocity += std::abs(t.qd[j] - bdmg.qd[j]) > 1e-3 ? 1 : 0;
    }
    QVERIFY(moved_velocity > 0);  // the check above compared something
  }

  void shareOutsideZeroToOneEndsOnTheBoxFace() {
    OptimalGaitController c(Policy(), Gait(), Balance(false), Compliance(0),
                            Corrector({100.f, -100.f, 100.f, -100.f}));
    Tick tick;
    JointTargets t;
    uint32_t flags = 0;
    c.Compute(tick.Input(), &t, &flags);
    const RecognizerInput& in = c.LastInput();
    const JointTargets bdmg = BdmgTargets(Policy(), tick);
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      const double x = in.command[e], y = in.nearest[e];
      const double face = e % 2 == 0 ? y : x;  // shares clamped to 1 and 0
      QCOMPARE(t.q[kExoJointIndex[e]], face);
      // on Y's face the reference's velocity, on X's the BDMG's
      const double qd = face == y ? in.nearest_qd[e] : bdmg.qd[kExoJointIndex[e]];
      QVERIFY(std::abs(t.qd[kExoJointIndex[e]] - qd) < 1e-9);
    }
  }

  void overloadThresholdsPerSegment_data() {
    QTest::addColumn<int>("leg");
    QTest::addColumn<float>("predicted_n");
    QTest::addColumn<bool>("flagged");
    QTest::newRow("thigh 170 N") << static_cast<int>(ForceLeg::kRightThigh) << 170.f << false;
    QTest::newRow("thigh 190 N") << static_cast<int>(ForceLeg::kLeftThigh) << 190.f << true;
    QTest::newRow("shank 60 N") << static_cast<int>(ForceLeg::kRightShank) << 60.f << false;
    QTest::newRow("shank 70 N") << static_cast<int>(ForceLeg::kLeftShank) << 70.f << true;
    QTest::newRow("no force, 500 N predicted")
        << static_cast<int>(ForceLeg::kNone) << 500.f << false;
  }
  void overloadThresholdsPerSegment() {
    QFETCH(int, leg);
    QFETCH(float, predicted_n);
    QFETCH(bool, flagged);
    OptimalGaitController c(Policy(), Gait(), Balance(true), Compliance(predicted_n),
                            Corrector({0, 0, 0, 0}));
    Tick tick;
    tick.state.force_leg = static_cast<ForceLeg>(leg);
    JointTargets t;
    uint32_t flags = 0;
    c.Compute(tick.Input(), &t, &flags);
    QCOMPARE(c.LastVerdict().overload, flagged);
    QCOMPARE(flags, flagged ? uint32_t{kControlAbnormal | kControlCorrected} : 0u);
    QVERIFY(std::abs(c.LastVerdict().force_next_n - predicted_n) < 1e-3);
  }

  // the yield option (not the paper's): on an overload the loaded joint goes to the wearer's
  // aim, the segment centre moved by F_x / k along its arc, with zero target velocity
  void yieldOnOverloadCommandsTheAim_data() {
    QTest::addColumn<int>("leg");
    QTest::addColumn<double>("radius");
    QTest::addColumn<float>("predicted_n");
    QTest::addColumn<bool>("yield");
    QTest::addColumn<bool>("moved");
    QTest::addColumn<double>("force_x");  // N, local x: < 0 backwards along the arc
    QTest::newRow("thigh overload") << int(ForceLeg::kRightThigh) << 0.24 << 250.f << true << true << -120.0;
    QTest::newRow("shank overload") << int(ForceLeg::kLeftShank) << 0.19 << 70.f << true << true << 40.0;
    QTest::newRow("thigh, no overload") << int(ForceLeg::kRightThigh) << 0.24 << 100.f << true << false << -120.0;
    QTest::newRow("option off") << int(ForceLeg::kLeftShank) << 0.19 << 70.f << false << false << 40.0;
  }
  void yieldOnOverloadCommandsTheAim() {
    QFETCH(int, leg);
    QFETCH(double, radius);
    QFETCH(float, predicted_n);
    QFETCH(bool, yield);
    QFETCH(bool, moved);
    QFETCH(double, force_x);
    OptimalGaitOptions options;
    options.yield_on_overload = yield;
    auto policy = Policy();
    OptimalGaitController c(policy, Gait(), Balance(true), Compliance(predicted_n), Corrector({0, 0, 0, 0}),
                            options);
    Tick tick;
    tick.state.force_leg = static_cast<ForceLeg>(leg);
    tick.state.force_local = Eigen::Vector3d(force_x, 0, 30);
    const std::size_t j = kExoJointIndex[static_cast<std::size_t>(leg)];
    const double q = tick.state.q[j];
    const double aim = -std::asin((-radius * std::sin(q) + force_x / 4000) / radius);
    const JointTargets bdmg = BdmgTargets(policy, tick);
    JointTargets t;
    uint32_t flags = 0;
    c.Compute(tick.Input(), &t, &flags);
    if (moved) {
      QVERIFY2(std::abs(t.q[j] - aim) < 1e-9, qPrintable(QString::number(t.q[j])));
      QVERIFY((aim - q) * force_x < 0);  // x = -r sin(q): a smaller x is a larger angle
      QCOMPARE(t.qd[j], 0.0);
      QVERIFY(flags & kControlCorrected);
    } else {
      QCOMPARE(t.q[j], bdmg.q[j]);  // the corrector's delta is 0: X stands
      QCOMPARE(t.qd[j], bdmg.qd[j]);
    }
  }

  void nonFiniteCorrectionLeavesTheBdmgCommand() {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    OptimalGaitController c(Policy(), Gait(), Balance(false), Compliance(0),
                            Corrector({0, nan, 0, 0}));
    Tick tick;
    JointTargets t;
    uint32_t flags = 0;
    QCOMPARE(c.Compute(tick.Input(), &t, &flags), ControlStatus::kOk);
    QCOMPARE(flags, uint32_t{kControlAbnormal});  // flagged, not corrected
    const JointTargets bdmg = BdmgTargets(Policy(), tick);
    for (std::size_t j : kExoJointIndex) QCOMPARE(t.q[j], bdmg.q[j]);
  }

  void nonFiniteRecognizerDoesNotFlag() {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    OptimalGaitController c(Policy(), Gait(),
                            ConstantModel(Kind::kBalance, kBalanceFeatureCount, {nan, 0}),
                            Compliance(0), Corrector({0.1f, 0.1f, 0.1f, 0.1f}));
    Tick tick;
    JointTargets t;
    uint32_t flags = 0;
    QCOMPARE(c.Compute(tick.Input(), &t, &flags), ControlStatus::kOk);
    QCOMPARE(flags, 0u);
    QVERIFY(!c.LastVerdict().finite);
  }

  void nonFiniteBdmgHolds() {
    OptimalGaitController c(Policy(false), Gait(), Balance(false), Compliance(0),
                            Corrector({0, 0, 0, 0}));
    Tick tick;
    JointTargets t;
    uint32_t flags = 99;
    QCOMPARE(c.Compute(tick.Input(), &t, &flags), ControlStatus::kHold);
    QCOMPARE(flags, 0u);
  }

  void refusesWrongModels() {
    auto ok = Corrector({0, 0, 0, 0});
    QVERIFY_THROWS_EXCEPTION(
        std::invalid_argument,
        OptimalGaitController(Policy(), Gait(), Compliance(0), Compliance(0), ok));
    QVERIFY_THROWS_EXCEPTION(
        std::invalid_argument,
        OptimalGaitController(Policy(), Gait(), Balance(true), Compliance(0), nullptr));
    // a corrector of Z − X, as written before session 11
    auto residual = ConstantModel(Kind::kCorrectorResidual, kCorrectorFeatureCount, {0, 0, 0, 0});
    QVERIFY_THROWS_EXCEPTION(
        std::invalid_argument,
        OptimalGaitController(Policy(), Gait(), Balance(true), Compliance(0), residual));
    // a balance network of the wrong width
    auto narrow = ConstantModel(Kind::kBalance, 12, {0, 1});
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument,
                             OptimalGaitController(Policy(), Gait(), narrow, Compliance(0), ok));
    QVERIFY_THROWS_EXCEPTION(
        std::invalid_argument,
        OptimalGaitController(nullptr, Gait(), Balance(true), Compliance(0), ok));
  }

  void computeDoesNotAllocate_data() {
    QTest::addColumn<bool>("flagged");
    QTest::newRow("unflagged") << false;
    QTest::newRow("flagged and corrected") << true;
  }
  void computeDoesNotAllocate() {
    QFETCH(bool, flagged);
    OptimalGaitController c(Policy(), Gait(), Balance(!flagged), Compliance(0),
                            Corrector({0.02f, 0.02f, 0.02f, 0.02f}));
    Tick tick;
    const ControlInput in = tick.Input();
    JointTargets t;
    uint32_t flags = 0;
    c.Compute(in, &t, &flags);  // warm-up
    long allocations = 0;
    for (int k = 0; k < 20; ++k) {
      tick.state.time_s += 0.02;  // a new tick: the BDMG evaluates again
      const test::AllocationScope scope;
      c.Compute(in, &t, &flags);
      allocations += scope.count();
    }
    QCOMPARE(allocations, 0L);
    QCOMPARE(flags != 0, flagged);
  }

  void recognizerInputs() {
    Tick tick;
    tick.state.support = ConvexPolygon::Hull(
        std::array<Eigen::Vector2d, 4>{Eigen::Vector2d(4.9, 1.9), Eigen::Vector2d(5.1, 1.9),
                                       Eigen::Vector2d(5.1, 2.2), Eigen::Vector2d(4.9, 2.2)}
            .data(),
        4);
    tick.state.support_centre = Eigen::Vector2d(5.0, 2.05);
    tick.state.xcom = Eigen::Vector2d(4.8, 2.3);
    tick.state.xcom_margin_m = -0.35;
    tick.state.balanced = true;
    tick.state.force_leg = ForceLeg::kLeftShank;
    tick.state.force_local = Eigen::Vector3d(30, 0, -5);
    tick.state.force_f_max = 65;
    const std::array<double, kExoJointCount> x = {0.1, -0.2, 0.3, 0.4};
    RecognizerInput in;
    FillRecognizerInput(tick.state, x, *Gait(), &in);
    // heading frame: the pelvis faces +y, so world +y is forward (x), world -x is left (y)
    QVERIFY(std::abs(in.zmp[0] - 0.1) < 1e-12 && std::abs(in.zmp[1]) < 1e-12);
    QVERIFY(std::abs(in.support_centre[0] - 0.05) < 1e-12 &&
            std::abs(in.support_centre[1]) < 1e-12);
    // XCoM 0.3 m ahead (world +y), 0.2 m left (world -x)
    QVERIFY(std::abs(in.xcom[0] - 0.3) < 1e-12 && std::abs(in.xcom[1] - 0.2) < 1e-12);
    QCOMPARE(in.xcom_margin, -0.35);
    QVERIFY(in.balanced);
    QCOMPARE(in.hull_points, 4);
    QCOMPARE(in.q, tick.state.q);
    QCOMPARE(in.force_leg, ForceLeg::kLeftShank);
    QCOMPARE(in.force_f_max, 65.0);
    QCOMPARE(in.command, x);
    // Y: the reference's nearest point to the measured exo angles
    std::array<double, kExoJointCount> exo;
    for (std::size_t e = 0; e < kExoJointCount; ++e) exo[e] = tick.state.q[kExoJointIndex[e]];
    QCOMPARE(in.nearest, Gait()->NearestPoint(exo).q);
    QCOMPARE(in.nearest_qd, Gait()->NearestPoint(exo).qd);
    // strap centres from the angles: right thigh about right_hip_y, left shank about left_knee_y
    QVERIFY(std::abs(in.segment_centre[0] + 0.24 * std::sin(tick.state.q[17])) < 1e-12);
    QVERIFY(std::abs(in.segment_centre[1] + 0.24 * std::cos(tick.state.q[17])) < 1e-12);
    QVERIFY(std::abs(in.segment_centre[6] + 0.19 * std::sin(tick.state.q[26])) < 1e-12);
    QVERIFY(std::abs(in.segment_centre[7] + 0.19 * std::cos(tick.state.q[26])) < 1e-12);
    // feature layout: X last in the balance and compliance vectors
    std::array<float, kBalanceFeatureCount> b{};
    std::array<float, kComplianceFeatureCount> s{};
    std::array<float, kCorrectorFeatureCount> k{};
    BalanceFeatures(in, b.data());
    ComplianceFeatures(in, s.data());
    CorrectorFeatures(in, k.data());
    for (int e = 0; e < 4; ++e) {
      QCOMPARE(b[static_cast<std::size_t>(kBalanceCommandOffset + e)],
               static_cast<float>(x[static_cast<std::size_t>(e)]));
      QCOMPARE(s[static_cast<std::size_t>(kComplianceCommandOffset + e)],
               static_cast<float>(x[static_cast<std::size_t>(e)]));
      QCOMPARE(k[static_cast<std::size_t>(kBalanceStateSize + kComplianceStateSize + e)],
               static_cast<float>(x[static_cast<std::size_t>(e)]));
      QCOMPARE(k[static_cast<std::size_t>(kBalanceStateSize + kComplianceStateSize + 4 + e)],
               static_cast<float>(in.nearest[static_cast<std::size_t>(e)]));
    }
    // M_B: ZMP, centre, XCoM, margin, hull points, q
    QCOMPARE(b[4], 0.3f);
    QCOMPARE(b[5], 0.2f);
    QCOMPARE(b[6], -0.35f);
    QCOMPARE(b[7], 1.0f);
    QCOMPARE(b[8], 4.0f);
    QCOMPARE(b[9], static_cast<float>(tick.state.q[0]));
    QCOMPARE(s[3 + 3], 1.0f);  // one-hot: left shank
    QCOMPARE(s[3 + 0] + s[3 + 1] + s[3 + 2], 0.0f);
    // airborne: no polygon, margin -inf, clipped to -1 m; a far XCoM clipped to ±1 m
    tick.state.support = ConvexPolygon();
    tick.state.xcom_margin_m = -std::numeric_limits<double>::infinity();
    tick.state.xcom = Eigen::Vector2d(5.0, 4.5);
    FillRecognizerInput(tick.state, x, *Gait(), &in);
    QCOMPARE(in.xcom_margin, -1.0);
    QCOMPARE(in.xcom[0], 1.0);
  }

  void sessionRecordsFlaggedAndCorrectedTicks() {
    Tick tick;
    tick.state.time_s = 0;  // session time starts at 0
    StillBackend backend(tick.state);
    auto policy = Policy();
    BdmgWearer wearer(policy);
    OptimalGaitController c(policy, Gait(), Balance(false), Compliance(0), Corrector({0, 0, 0, 0}));
    EventLog log;
    SessionConfig config;
    config.duration_s = 0.2;
    config.start_phase = tick.phase;
    SessionRunner runner(config, backend, wearer, c, Gait(), {&log}, nullptr);
    const SessionOutcome outcome = runner.Run();
    QString all;
    for (const SessionEvent& e : log.events)
      all += QString::fromStdString(std::string(e.Message())) + "; ";
    QVERIFY2(outcome == SessionOutcome::kCompleted, qPrintable(all));
    int abnormal = 0, corrected = 0;
    for (const SessionEvent& e : log.events) {
      abnormal += e.type == EventType::kAbnormalCommand ? 1 : 0;
      corrected += e.type == EventType::kCorrection ? 1 : 0;
    }
    QCOMPARE(static_cast<int>(log.samples.size()), 10);
    QCOMPARE(abnormal, 10);
    QCOMPARE(corrected, 10);
    for (const Sample& s : log.samples) {
      QVERIFY(s.flags & kSampleAbnormal);
      QVERIFY(s.flags & kSampleCorrected);
    }
  }

  // balance threshold 0 leaves the balance check out (the wiring does this for a network no
  // better than its majority class); the controller's note opens the session record
  void balanceCheckOffIsNotedAndFlagsNothing() {
    Tick tick;
    tick.state.time_s = 0;
    StillBackend backend(tick.state);
    auto policy = Policy();
    BdmgWearer wearer(policy);
    OptimalGaitOptions options;
    options.balance_threshold = 0;
    options.note = "balance check off: test";
    OptimalGaitController c(policy, Gait(), Balance(false), Compliance(0), Corrector({0, 0, 0, 0}), options);
    EventLog log;
    SessionConfig config;
    config.duration_s = 0.2;
    config.start_phase = tick.phase;
    SessionRunner runner(config, backend, wearer, c, Gait(), {&log}, nullptr);
    QCOMPARE(runner.Run(), SessionOutcome::kCompleted);
    int abnormal = 0, notes = 0;
    for (const SessionEvent& e : log.events) {
      abnormal += e.type == EventType::kAbnormalCommand ? 1 : 0;
      if (e.type == EventType::kInfo && e.Message() == "balance check off: test") {
        ++notes;
        QCOMPARE(e.time_s, 0.0);
      }
    }
    QCOMPARE(abnormal, 0);
    QCOMPARE(notes, 1);
    QVERIFY(!c.LastVerdict().imbalance);
  }
};

}  // namespace exo

QTEST_APPLESS_MAIN(exo::OptimalGaitControllerTest)
#include "optimal_gait_controller_test.moc"
