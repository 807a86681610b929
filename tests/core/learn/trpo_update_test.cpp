// Tests of core/learn/trpo_update.h: conjugate gradient, the trust-region step, the value fit.

#include "core/learn/trpo_update.h"

#include <QtTest>
#include <algorithm>
#include <cmath>
#include <random>
#include <set>

namespace exo {
namespace {

Eigen::MatrixXf RandomMatrix(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  std::normal_distribution<float> normal(0.0f, 1.0f);
  Eigen::MatrixXf m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    m.data()[i] = normal(rng);
  }
  return m;
}

}  // namespace

class TrpoUpdateTest : public QObject {
  Q_OBJECT

 private slots:
  void conjugateGradientSolvesSpdSystem() {
    std::mt19937_64 rng(1);
    const Eigen::MatrixXf a = RandomMatrix(5, 5, rng);
    const Eigen::MatrixXf spd = a * a.transpose() + Eigen::MatrixXf::Identity(5, 5);
    const Eigen::VectorXf b = RandomMatrix(5, 1, rng);
    int calls = 0;
    const Eigen::VectorXf x = ConjugateGradient(
        [&](const Eigen::VectorXf& v) {
          ++calls;
          return Eigen::VectorXf(spd * v);
        },
        b, 5);
    QVERIFY2((spd * x - b).norm() < 1e-3f * b.norm(), std::to_string((spd * x - b).norm()).c_str());
    QVERIFY(calls <= 5);
    // fewer iterations: a worse but still descending solution
    const Eigen::VectorXf x1 =
        ConjugateGradient([&](const Eigen::VectorXf& v) { return Eigen::VectorXf(spd * v); }, b, 1);
    QVERIFY((spd * x1 - b).norm() > (spd * x - b).norm());
  }

  void randomSubsetIsDeterministicAndDistinct() {
    const auto a = RandomSubset(1000, 200, 42);
    const auto b = RandomSubset(1000, 200, 42);
    const auto c = RandomSubset(1000, 200, 43);
    QVERIFY(a == b);
    QVERIFY(a != c);
    const std::set<Eigen::Index> unique(a.begin(), a.end());
    QCOMPARE(unique.size(), std::size_t{200});
    QVERIFY(*unique.begin() >= 0 && *unique.rbegin() < 1000);
    QCOMPARE(RandomSubset(10, 10, 1).size(), std::size_t{10});
  }

  void policyStepStaysInTrustRegionAndImproves_data() {
    QTest::addColumn<double>("fvp_fraction");
    QTest::newRow("full batch FVP") << 1.0;
    QTest::newRow("20 % FVP subsample") << 0.2;
  }
  void policyStepStaysInTrustRegionAndImproves() {
    QFETCH(double, fvp_fraction);
    std::mt19937_64 rng(2);
    GaussianPolicy::Options options;
    options.hidden = {16};
    GaussianPolicy policy(3, 2, options, rng);
    const Eigen::MatrixXf obs = RandomMatrix(3, 400, rng);
    Eigen::MatrixXf actions = RandomMatrix(2, 400, rng) * std::exp(-1.0f);
    // the better actions are those with a large first component
    Eigen::VectorXd advantages = actions.row(0).transpose().cast<double>();
    advantages = (advantages.array() - advantages.mean()) /
                 std::sqrt((advantages.array() - advantages.mean()).square().mean());
    TrpoConfig config;
    config.fvp_fraction = fvp_fraction;
    const Eigen::VectorXf before = policy.Parameters();
    const PolicyStepResult r = TrpoPolicyStep(policy, obs, actions, advantages, config, 7);
    QVERIFY(r.accepted);
    // with the full batch the quadratic model is good and the first step fits; a subsample's
    // Fisher is noisier and may need a halving (KL / 4)
    const double lowest = fvp_fraction == 1.0 ? 0.5 : 0.2;
    // the line search accepts up to 1.5 max_kl (core/learn/trpo_update.cpp, as OpenAI baselines)
    QVERIFY2(r.kl <= 1.5 * config.max_kl && r.kl > lowest * config.max_kl,
             (std::to_string(r.kl) + ", backtracks " + std::to_string(r.backtracks)).c_str());
    QVERIFY(r.surrogate_improvement > 0);
    QVERIFY(r.expected_improvement > 0);
    QVERIFY(policy.Parameters() != before);
    // the mean of action 0 moved up
    Mlp::Workspace ws = policy.MakeWorkspace();
    GaussianPolicy old(policy);
    old.SetParameters(before);
    const Eigen::VectorXf x = obs.col(0);
    QVERIFY(policy.Act(x, ws)[0] > old.Act(x, ws)[0]);
  }

  void rejectedStepLeavesPolicyUnchanged() {
    std::mt19937_64 rng(3);
    GaussianPolicy::Options options;
    options.hidden = {8};
    GaussianPolicy policy(3, 2, options, rng);
    const Eigen::MatrixXf obs = RandomMatrix(3, 50, rng);
    const Eigen::MatrixXf actions = RandomMatrix(2, 50, rng);
    const Eigen::VectorXd advantages = RandomMatrix(50, 1, rng).cast<double>();
    TrpoConfig config;
    config.max_kl = 1e-30;  // no step can satisfy it
    config.line_search_steps = 3;
    const Eigen::VectorXf before = policy.Parameters();
    const PolicyStepResult r = TrpoPolicyStep(policy, obs, actions, advantages, config, 1);
    QVERIFY(!r.accepted);
    QVERIFY(policy.Parameters() == before);
  }

  void valueFitReducesError() {
    std::mt19937_64 rng(4);
    ValueNetwork value(2, {{32, 32}, Activation::kTanh}, rng);
    const Eigen::MatrixXf obs = RandomMatrix(2, 512, rng);
    Eigen::VectorXd targets(512);
    for (int i = 0; i < 512; ++i) {
      targets[i] = 3.0 * std::sin(obs(0, i)) + obs(1, i) * obs(1, i);
    }
    Adam::Options options;
    options.learning_rate = 1e-2f;
    Adam adam(value.network().NumParameters(), options);
    const double initial = FitValue(value, adam, obs, targets, 0, 64, 1);
    double last = FitValue(value, adam, obs, targets, 1, 64, 1);
    for (int i = 0; i < 30; ++i) {
      last = FitValue(value, adam, obs, targets, 1, 64, 2 + static_cast<uint64_t>(i));
    }
    QVERIFY2(last < 0.1 * initial,
             (std::to_string(last) + " vs " + std::to_string(initial)).c_str());
    QCOMPARE(adam.step_count(), int64_t{31 * 8});
  }
};

}  // namespace exo

QTEST_APPLESS_MAIN(exo::TrpoUpdateTest)
#include "trpo_update_test.moc"
