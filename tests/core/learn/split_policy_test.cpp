// Tests of core/learn/split_policy.h: the policy step's batch passes on several threads compute
// what one policy computes on the whole batch.

#include "core/learn/split_policy.h"

#include <QtTest>
#include <random>

namespace exo {
namespace {

Eigen::MatrixXf RandomMatrix(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  std::normal_distribution<float> normal(0.0f, 1.0f);
  Eigen::MatrixXf m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
  return m;
}

// largest |a - b| relative to the largest |a|
double RelativeError(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1e-30f, a.cwiseAbs().maxCoeff());
}

struct Problem {
  std::mt19937_64 rng{3};
  GaussianPolicy policy{7, 3, GaussianPolicy::Options{{16, 16}}, rng};
  Eigen::MatrixXf observations = RandomMatrix(7, 101, rng);  // odd: unequal shares
  Eigen::MatrixXf actions = RandomMatrix(3, 101, rng);
  Eigen::VectorXd weights = RandomMatrix(101, 1, rng).cast<double>();
  Eigen::VectorXf v = RandomMatrix(policy.NumParameters(), 1, rng);
};

}  // namespace

class SplitPolicyTest : public QObject {
  Q_OBJECT

 private slots:
  void oneThreadIsTheWholeBatchBitForBit() {
    Problem p;
    GaussianPolicy whole = p.policy;
    SplitPolicy split(p.policy, 1);
    QVERIFY(split.ForwardMean(p.observations) == whole.ForwardMean(p.observations));
    QVERIFY(split.LogProbGradient(p.actions, p.weights) ==
            whole.LogProbGradient(p.actions, p.weights));
    QVERIFY(split.FisherVectorProduct(p.v) == whole.FisherVectorProduct(p.v));
  }

  void threadsGiveTheWholeBatchsResults_data() {
    QTest::addColumn<int>("threads");
    QTest::newRow("2") << 2;
    QTest::newRow("3") << 3;
    QTest::newRow("more threads than columns") << 150;
  }
  void threadsGiveTheWholeBatchsResults() {
    QFETCH(int, threads);
    Problem p;
    GaussianPolicy whole = p.policy;
    SplitPolicy split(p.policy, threads);
    const Eigen::MatrixXf means = split.ForwardMean(p.observations);
    QVERIFY(RelativeError(whole.ForwardMean(p.observations), means) < 1e-6);
    const double g = RelativeError(whole.LogProbGradient(p.actions, p.weights),
                                   split.LogProbGradient(p.actions, p.weights));
    QVERIFY2(g < 1e-5, qPrintable(QString::number(g)));
    const double f = RelativeError(whole.FisherVectorProduct(p.v), split.FisherVectorProduct(p.v));
    QVERIFY2(f < 1e-5, qPrintable(QString::number(f)));
    // new parameters reach every copy
    const Eigen::VectorXf moved = p.policy.Parameters() * 1.5f;
    split.SetParameters(moved);
    whole.SetParameters(moved);
    QVERIFY(RelativeError(whole.ForwardMean(p.observations), split.ForwardMean(p.observations)) <
            1e-6);
  }

  void refusesZeroThreads() {
    Problem p;
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, SplitPolicy(p.policy, 0));
  }
};

}  // namespace exo

QTEST_APPLESS_MAIN(exo::SplitPolicyTest)
#include "split_policy_test.moc"
