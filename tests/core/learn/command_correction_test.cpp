// Tests of core/learn/command_correction.h: the PSO correction of §4.1 searches only the box
// between X and Y, finds the optimum of a known objective, keeps X when nothing beats it, and
// the corrector's data set holds the share of the way from X to Y; the strap-model R_s
// (StrapForceAtCommand) against values computed by hand, and the PSO under it moving the
// loaded joint towards the wearer's aim.

#include "core/learn/command_correction.h"

#include <QtTest>
#include <cmath>

namespace exo {
namespace {

using Kind = SupervisedModel::Kind;

// balance logits [0, w·X_joint]: P(balanced) = sigmoid(w X_joint), increasing with that joint
SupervisedModel BalanceRising(int joint, float w) {
  Mlp net(kBalanceFeatureCount, {2}, {Activation::kLinear});
  Eigen::VectorXf p = Eigen::VectorXf::Zero(net.NumParameters());
  net.SetParameters(p);
  net.Weight(0)(1, kBalanceCommandOffset + joint) = w;
  return SupervisedModel(Kind::kBalance, kRecognizerSpecVersion, std::move(net),
                         RunningNormalizer(kBalanceFeatureCount), Eigen::VectorXf::Ones(2));
}

// predicted force = bias (N), whatever the input
SupervisedModel ComplianceConstant(float force_n) {
  Mlp net(kComplianceFeatureCount, {1}, {Activation::kLinear});
  Eigen::VectorXf p = Eigen::VectorXf::Zero(net.NumParameters());
  p[net.layer(0).bias_offset] = force_n / 100.0f;
  net.SetParameters(p);
  return SupervisedModel(Kind::kCompliance, kRecognizerSpecVersion, std::move(net),
                         RunningNormalizer(kComplianceFeatureCount),
                         Eigen::VectorXf::Constant(1, 100));
}

RecognizerInput Input() {
  RecognizerInput in;
  in.command = {0.2, -0.4, 0.9, 0.1};
  in.nearest = {-0.1, -0.2, 0.3, 0.1};  // the last joint: X = Y, a pinned dimension
  in.force_leg = ForceLeg::kRightThigh;
  in.force_f_max = 300;
  return in;
}

// The right thigh measured at hip angle `theta`, pushed by the wearer towards hip angle `aim`
// (both on the strap arc, so |F| = k · chord = k · 2 r sin(|theta − aim| / 2)).
RecognizerInput ThighPushedTowards(double theta, double aim) {
  RecognizerInput in = Input();
  const double r = kThighCentreRadiusM, k = kStrapStiffnessNPerM;
  in.segment_centre[0] = -r * std::sin(theta);
  in.segment_centre[1] = -r * std::cos(theta);
  in.force = {k * (-r * std::sin(aim) - in.segment_centre[0]), 0,
              k * (-r * std::cos(aim) - in.segment_centre[1])};
  return in;
}

}  // namespace

class CommandCorrectionTest : public QObject {
  Q_OBJECT

 private slots:
  void scoresAreTheObjectiveOfSection41() {
    const SupervisedModel b = BalanceRising(0, 0.0f);   // P(balanced) = 0.5 everywhere
    const SupervisedModel c = ComplianceConstant(150);  // r_s = (150/300)^3 = 0.125
    CommandObjective f(b, c, ComplianceObjective::kNetwork);
    const CommandScore s = f.Score(Input(), Input().command);
    QVERIFY(std::abs(s.r_b - 0.5) < 1e-6);
    QVERIFY(std::abs(s.r_s - 0.125) < 1e-6);
    QVERIFY(std::abs(s.objective - 0.3125) < 1e-6);
  }

  void findsTheBestCornerOfTheBox() {
    // P(balanced) rises with the right knee's command: the optimum is its upper bound max(X, Y)
    const SupervisedModel b = BalanceRising(2, 8.0f);
    const SupervisedModel c = ComplianceConstant(0);
    CommandObjective f(b, c, ComplianceObjective::kNetwork);
    const RecognizerInput in = Input();
    PsoOptions o;
    o.termination_value.reset();
    const CorrectionOutcome r = OptimizeCommand(f, in, o, 3);
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      QVERIFY(r.z[e] >= std::min(in.command[e], in.nearest[e]));
      QVERIFY(r.z[e] <= std::max(in.command[e], in.nearest[e]));
    }
    QVERIFY2(std::abs(r.z[2] - 0.9) < 1e-3, qPrintable(QString::number(r.z[2])));
    QCOMPARE(r.z[3], 0.1);
    QVERIFY(r.best.objective >= r.original.objective);
    QCOMPARE(r.iterations, 200);
    // deterministic per seed
    const CorrectionOutcome again = OptimizeCommand(f, in, o, 3);
    QCOMPARE(again.z, r.z);
  }

  void movesTowardsTheReferenceWhenThatIsBetter() {
    // P(balanced) falls with the right hip's command: the best is min(X, Y) = Y there
    const SupervisedModel b = BalanceRising(0, -8.0f);
    const SupervisedModel c = ComplianceConstant(0);
    CommandObjective f(b, c, ComplianceObjective::kNetwork);
    const CorrectionOutcome r = OptimizeCommand(f, Input(), PsoOptions{}, 5);
    QVERIFY2(std::abs(r.z[0] - (-0.1)) < 1e-3, qPrintable(QString::number(r.z[0])));
    QVERIFY(r.best.objective > r.original.objective);
  }

  void strapForceAtACommandIsSection52sLaw() {
    const RecognizerInput in = ThighPushedTowards(0.3, 0.1);
    const double k = kStrapStiffnessNPerM, r = kThighCentreRadiusM;
    const double at_theta = std::hypot(in.force[0], in.force[2]);
    QVERIFY(std::abs(at_theta - k * 2 * r * std::sin(0.1)) < 1e-9);  // 191.7 N
    double command[4] = {0.3, 0, 0, 0};
    QVERIFY(std::abs(StrapForceAtCommand(in, command) - at_theta) < 1e-9);  // where it is: |F|
    command[0] = 0.2;  // half-way to the aim
    QVERIFY(std::abs(StrapForceAtCommand(in, command) - k * 2 * r * std::sin(0.05)) < 1e-9);
    command[0] = 0.1;  // at the aim
    QVERIFY(StrapForceAtCommand(in, command) < 1e-9);
    command[0] = 0.5;  // away from it
    QVERIFY(std::abs(StrapForceAtCommand(in, command) - k * 2 * r * std::sin(0.2)) < 1e-9);
    RecognizerInput none = in;
    none.force_leg = ForceLeg::kNone;
    QCOMPARE(StrapForceAtCommand(none, command), 0.0);
  }

  void strapObjectiveMovesTheLoadedJointTowardsTheAim() {
    // X hip 0.2 (Input), Y hip -0.1; the wearer wants hip -0.3: the best point of Ω for the
    // strap is Y's end. P(balanced) is flat, so only R_s decides.
    const RecognizerInput in = ThighPushedTowards(0.2, -0.3);
    const SupervisedModel b = BalanceRising(0, 0.0f);
    const SupervisedModel c = ComplianceConstant(0);  // the network would see no force at all
    CommandObjective strap(b, c);
    const CorrectionOutcome r = OptimizeCommand(strap, in, PsoOptions{}, 2);
    QVERIFY2(std::abs(r.z[0] - (-0.1)) < 1e-3, qPrintable(QString::number(r.z[0])));
    QVERIFY(r.best.r_s > r.original.r_s);
    // the network objective with its constant prediction has no reason to move
    CommandObjective network(b, c, ComplianceObjective::kNetwork);
    QCOMPARE(network.Score(in, {-0.1, -0.4, 0.9, 0.1}).objective,
             network.Score(in, in.command).objective);
  }

  void terminatesEarlyWhenGoodEnough() {
    const SupervisedModel b = BalanceRising(2, 8.0f);  // P(balanced) ≈ 1 for knee commands > 0.4
    const SupervisedModel c = ComplianceConstant(0);
    CommandObjective f(b, c, ComplianceObjective::kNetwork);
    const CorrectionOutcome r = OptimizeCommand(f, Input(), PsoOptions{}, 1);
    QVERIFY(r.terminated);
    QVERIFY(r.iterations < 200);
    QVERIFY(r.best.objective >= 0.95);
  }

  void correctorDatasetHoldsSharesOfTheWayToY() {
    // Input(): X = (0.2, -0.4, 0.9, 0.1), Y = (-0.1, -0.2, 0.3, 0.1)
    std::vector<ProcessSample> samples(2);
    samples[0].input = Input();
    samples[1].input = Input();
    samples[1].input.command[1] = -0.3;
    samples[1].input.command[2] = 0.302;  // a box narrower than kNarrowBoxRad
    const std::vector<std::array<double, kExoJointCount>> z = {{0.0, -0.3, 0.5, 0.1},
                                                               {-0.1, -0.25, 0.301, 0.1}};
    const std::vector<int64_t> keys = {7, 8};
    const CorrectorDataset d = MakeCorrectorDataset(samples, z, keys);
    QCOMPARE(d.features.rows(), Eigen::Index{kCorrectorFeatureCount});
    QCOMPARE(d.targets.rows(), Eigen::Index{4});
    QVERIFY(std::abs(d.targets(0, 0) - 2.0f / 3.0f) < 1e-6);  // (0 - 0.2) / (-0.1 - 0.2)
    QVERIFY(std::abs(d.targets(1, 0) - 0.5f) < 1e-6);         // (-0.3 + 0.4) / (-0.2 + 0.4)
    QVERIFY(std::abs(d.targets(2, 0) - 2.0f / 3.0f) < 1e-6);  // (0.5 - 0.9) / (0.3 - 0.9)
    QCOMPARE(d.targets(3, 0), 0.0f);                          // X = Y
    QCOMPARE(d.targets(0, 1), 1.0f);                          // Z = Y
    QVERIFY(std::abs(d.targets(1, 1) - 0.5f) < 1e-6);         // (-0.25 + 0.3) / (-0.2 + 0.3)
    QCOMPARE(d.targets(2, 1), 0.0f);                          // narrow box
    QCOMPARE(d.episode_keys, keys);
  }
};

}  // namespace exo

QTEST_APPLESS_MAIN(exo::CommandCorrectionTest)
#include "command_correction_test.moc"
