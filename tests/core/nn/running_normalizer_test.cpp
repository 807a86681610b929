// Tests of core/nn/running_normalizer.h and core/nn/adam.h.

#include "core/nn/running_normalizer.h"

#include <QtTest>
#include <cmath>
#include <random>

#include "core/nn/adam.h"

namespace exo {

class RunningNormalizerTest : public QObject {
  Q_OBJECT

 private slots:
  void matchesTwoPassStatistics() {
    std::mt19937_64 rng(1);
    std::normal_distribution<float> normal(3.0f, 2.0f);
    Eigen::MatrixXf data(3, 500);
    for (Eigen::Index i = 0; i < data.size(); ++i) {
      data.data()[i] = normal(rng);
    }
    data.row(2) *= 100.0f;
    RunningNormalizer n(3);
    n.Update(data);
    const Eigen::MatrixXd d = data.cast<double>();
    const Eigen::VectorXd mean = d.rowwise().mean();
    const Eigen::VectorXd var = (d.colwise() - mean).array().square().rowwise().mean();
    QCOMPARE(n.count(), 500.0);
    QVERIFY((n.mean() - mean).cwiseAbs().maxCoeff() < 1e-9 * 300);
    QVERIFY(((n.Variance() - var).array() / var.array()).abs().maxCoeff() < 1e-9);
  }

  void mergeEqualsSequentialUpdates() {
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<float> uniform(-5.0f, 9.0f);
    Eigen::MatrixXf data(4, 301);
    for (Eigen::Index i = 0; i < data.size(); ++i) {
      data.data()[i] = uniform(rng);
    }
    RunningNormalizer all(4);
    all.Update(data);
    RunningNormalizer a(4);
    RunningNormalizer b(4);
    RunningNormalizer c(4);
    RunningNormalizer empty(4);
    a.Update(data.leftCols(100));
    b.Update(data.middleCols(100, 1));
    c.Update(data.rightCols(200));
    RunningNormalizer merged(4);
    merged.Merge(a);
    merged.Merge(empty);
    merged.Merge(b);
    merged.Merge(c);
    QCOMPARE(merged.count(), 301.0);
    QVERIFY((merged.mean() - all.mean()).norm() < 1e-10);
    QVERIFY((merged.Variance() - all.Variance()).norm() < 1e-9);
    // deterministic: the same merge order gives bit-identical statistics
    RunningNormalizer again(4);
    again.Merge(a);
    again.Merge(b);
    again.Merge(c);
    QVERIFY(again.mean() == merged.mean());
    QVERIFY(again.sum_squared_deviations() == merged.sum_squared_deviations());
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, merged.Merge(RunningNormalizer(3)));
  }

  void extraFeaturesStartAtUnitVariance() {
    RunningNormalizer n(2);
    n.Update(Eigen::MatrixXf::Random(2, 50) * 3.0f);
    const RunningNormalizer wider = n.WithExtraFeatures(2);
    QCOMPARE(wider.size(), 4);
    QCOMPARE(wider.count(), n.count());
    QVERIFY(wider.mean().head(2) == n.mean());
    QVERIFY((wider.Variance().head(2) - n.Variance()).cwiseAbs().maxCoeff() < 1e-12);
    QCOMPARE(wider.mean()[2], 0.0);
    QVERIFY(std::abs(wider.Variance()[3] - 1.0) < 1e-12);
  }

  void normalizesAndClips() {
    RunningNormalizer n(2, 3.0f);
    const float identity_in[2] = {2.0f, -7.0f};
    float out[2];
    n.Normalize(identity_in, out);  // no samples yet: mean 0, variance 1, clip only
    QCOMPARE(out[0], 2.0f);
    QCOMPARE(out[1], -3.0f);
    Eigen::MatrixXf data(2, 4);
    data << 1, 3, 1, 3,  // mean 2, variance 1
        10, 10, 10, 10;  // variance 0
    n.Update(data);
    const float in[2] = {3.5f, 10.0f};
    n.Normalize(in, out);
    QVERIFY(std::abs(out[0] - 1.5f) < 1e-6f);
    QCOMPARE(out[1], 0.0f);
    const float far[2] = {100.0f, 10.001f};
    n.Normalize(far, out);
    QCOMPARE(out[0], 3.0f);
    QCOMPARE(out[1], 3.0f);  // tiny variance: clipped, not infinite
  }

  void adamFirstStepAndConvergence() {
    Adam::Options options;
    options.learning_rate = 0.1f;
    Adam adam(2, options);
    Eigen::VectorXf x(2);
    x << 1.0f, -2.0f;
    Eigen::VectorXf g(2);
    g << 4.0f, -0.5f;
    adam.Step(x, g);
    // bias-corrected first step: lr · g / (|g| + eps) = lr · sign(g)
    QVERIFY(std::abs(x[0] - 0.9f) < 1e-6f);
    QVERIFY(std::abs(x[1] + 1.9f) < 1e-6f);
    QCOMPARE(adam.step_count(), int64_t{1});
    // minimise ½ |x - t|²
    Eigen::VectorXf target(2);
    target << 0.3f, 0.7f;
    for (int i = 0; i < 500; ++i) {
      adam.Step(x, x - target);
    }
    QVERIFY((x - target).norm() < 1e-2f);
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, adam.Step(x, Eigen::VectorXf(3)));
  }
};

}  // namespace exo

QTEST_APPLESS_MAIN(exo::RunningNormalizerTest)
#include "running_normalizer_test.moc"
