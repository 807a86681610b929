// Tests of core/nn/mlp.h: a forward pass computed by hand, gradients and forward-mode
// derivatives against finite differences, and an allocation-free single-sample pass.

#include "core/nn/mlp.h"

#include <QtTest>
#include <cmath>
#include <random>
#include <string>

#include "core/nn/model_file.h"
#include "tests/core/nn/allocation_counter.h"

namespace exo {
namespace {

// 2-3-1 network with the weights of the hand calculation below.
Mlp HandNet(Activation hidden) {
  Mlp net(2, {3, 1}, {hidden, Activation::kLinear});
  net.Weight(0) << 0.1f, 0.2f, -0.3f, 0.4f, 0.5f, -0.6f;
  net.Bias(0) << 0.01f, 0.02f, 0.03f;
  net.Weight(1) << 0.7f, -0.8f, 0.9f;
  net.Bias(1) << 0.05f;
  return net;
}

Eigen::MatrixXf RandomMatrix(int rows, int cols, std::mt19937_64& rng) {
  std::normal_distribution<float> normal(0.0f, 1.0f);
  Eigen::MatrixXf m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    m.data()[i] = normal(rng);
  }
  return m;
}

// L = Σ c ⊙ f(x), in double so that the finite differences see float rounding only once
double Loss(Mlp& net, const Eigen::MatrixXf& x, const Eigen::MatrixXf& c) {
  return net.Forward(x).cast<double>().cwiseProduct(c.cast<double>()).sum();
}

bool Close(double analytic, double numeric, double abs_tol, double rel_tol) {
  return std::abs(analytic - numeric) <= abs_tol + rel_tol * std::abs(numeric);
}

}  // namespace

class MlpTest : public QObject {
  Q_OBJECT

 private slots:
  void forwardMatchesHandCalculation_data() {
    QTest::addColumn<int>("activation");
    QTest::addColumn<double>("expected");
    // z1 = W1 x + b1 = (0.51, 0.52, -0.67) for x = (1, 2)
    // tanh: (0.469945, 0.477700, -0.584980); out = 0.7 h1 - 0.8 h2 + 0.9 h3 + 0.05
    QTest::newRow("tanh") << static_cast<int>(Activation::kTanh) << -0.5296802650743279;
    // relu: (0.51, 0.52, 0); out = 0.357 - 0.416 + 0 + 0.05
    QTest::newRow("relu") << static_cast<int>(Activation::kRelu) << -0.009;
    // linear: 0.357 - 0.416 - 0.603 + 0.05
    QTest::newRow("linear") << static_cast<int>(Activation::kLinear) << -0.612;
  }
  void forwardMatchesHandCalculation() {
    QFETCH(int, activation);
    QFETCH(double, expected);
    Mlp net = HandNet(static_cast<Activation>(activation));
    QCOMPARE(net.NumParameters(), Eigen::Index{13});
    Eigen::MatrixXf x(2, 2);
    x << 1.0f, 0.0f, 2.0f, 0.0f;  // column 0 = (1, 2), column 1 = (0, 0)
    const Eigen::MatrixXf y = net.Forward(x);
    QCOMPARE(y.rows(), Eigen::Index{1});
    QCOMPARE(y.cols(), Eigen::Index{2});
    QVERIFY2(std::abs(y(0, 0) - expected) < 1e-6, std::to_string(y(0, 0)).c_str());
    // x = 0: out = W2 f(b1) + b2
    auto f = [&](double z) {
      return activation == static_cast<int>(Activation::kTanh)   ? std::tanh(z)
             : activation == static_cast<int>(Activation::kRelu) ? std::max(z, 0.0)
                                                                 : z;
    };
    const double at_zero = 0.7 * f(0.01) - 0.8 * f(0.02) + 0.9 * f(0.03) + 0.05;
    QVERIFY(std::abs(y(0, 1) - at_zero) < 1e-6);
    // the single-sample pass gives the same value
    Mlp::Workspace ws = net.MakeWorkspace();
    const Eigen::VectorXf x0 = x.col(0);
    QCOMPARE(net.ForwardOne(x0, ws)[0], y(0, 0));
  }

  void gradientMatchesFiniteDifferences_data() {
    QTest::addColumn<int>("hidden");
    QTest::newRow("tanh") << static_cast<int>(Activation::kTanh);
    QTest::newRow("relu") << static_cast<int>(Activation::kRelu);
  }
  void gradientMatchesFiniteDifferences() {
    QFETCH(int, hidden);
    const auto act = static_cast<Activation>(hidden);
    std::mt19937_64 rng(7);
    Mlp net(3, {5, 4, 2}, {act, act, Activation::kLinear});
    net.InitializeXavier(rng);
    // non-zero biases so that every parameter matters
    Eigen::VectorXf p =
        net.Parameters() + 0.1f * RandomMatrix(static_cast<int>(net.NumParameters()), 1, rng);
    net.SetParameters(p);
    const Eigen::MatrixXf x = RandomMatrix(3, 6, rng);
    const Eigen::MatrixXf c = RandomMatrix(2, 6, rng);

    net.Forward(x);
    net.ZeroGradient();
    Eigen::MatrixXf d_input;
    net.Backward(c, &d_input);
    const Eigen::VectorXf grad = net.Gradient();
    // gradients accumulate: a second Backward doubles them
    net.Backward(c);
    QVERIFY((net.Gradient() - 2.0f * grad).norm() < 1e-5f * grad.norm());

    const float h = 1e-2f;
    int checked = 0;
    for (Eigen::Index k = 0; k < p.size(); ++k) {
      Eigen::VectorXf q = p;
      q[k] += h;
      net.SetParameters(q);
      const double up = Loss(net, x, c);
      q[k] -= 2 * h;
      net.SetParameters(q);
      const double down = Loss(net, x, c);
      const double numeric = (up - down) / (2.0 * h);
      QVERIFY2(Close(grad[k], numeric, 2e-3, 1e-2),
               ("parameter " + std::to_string(k) + ": backprop " + std::to_string(grad[k]) +
                ", finite difference " + std::to_string(numeric))
                   .c_str());
      checked += grad[k] != 0.0f ? 1 : 0;
    }
    QVERIFY(checked > p.size() / 2);  // the check is not vacuous
    net.SetParameters(p);
    for (Eigen::Index k = 0; k < x.size(); ++k) {
      Eigen::MatrixXf xu = x;
      xu.data()[k] += h;
      Eigen::MatrixXf xd = x;
      xd.data()[k] -= h;
      const double numeric = (Loss(net, xu, c) - Loss(net, xd, c)) / (2.0 * h);
      QVERIFY2(Close(d_input.data()[k], numeric, 2e-3, 1e-2), std::to_string(k).c_str());
    }
  }

  void forwardTangentMatchesFiniteDifferences() {
    std::mt19937_64 rng(11);
    Mlp net(4, {6, 6, 3}, {Activation::kTanh, Activation::kTanh, Activation::kLinear});
    net.InitializeOrthogonal(rng, 1.0f, 1.0f);
    const Eigen::VectorXf p = net.Parameters();
    const Eigen::VectorXf v = RandomMatrix(static_cast<int>(p.size()), 1, rng);
    const Eigen::MatrixXf x = RandomMatrix(4, 5, rng);
    net.Forward(x);
    const Eigen::MatrixXf jv = net.ForwardTangent(v);
    const float h = 1e-2f;
    net.SetParameters(p + h * v);
    const Eigen::MatrixXd up = net.Forward(x).cast<double>();
    net.SetParameters(p - h * v);
    const Eigen::MatrixXd down = net.Forward(x).cast<double>();
    const Eigen::MatrixXd numeric = (up - down) / (2.0 * h);
    const double error = (jv.cast<double>() - numeric).norm();
    QVERIFY2(error < 1e-2 * numeric.norm() && numeric.norm() > 0.1,
             (std::to_string(error) + " vs " + std::to_string(numeric.norm())).c_str());
  }

  void orthogonalInitIsOrthogonalAndSeeded() {
    std::mt19937_64 a(3);
    std::mt19937_64 b(3);
    Mlp n1(8, {5, 12}, {Activation::kTanh, Activation::kLinear});
    Mlp n2 = n1;
    n1.InitializeOrthogonal(a, 2.0f, 0.5f);
    n2.InitializeOrthogonal(b, 2.0f, 0.5f);
    QVERIFY(n1.Parameters() == n2.Parameters());
    // 5x8: orthonormal rows, times the gain
    const Eigen::MatrixXf w0 = n1.Weight(0);
    QVERIFY((w0 * w0.transpose() - 4.0f * Eigen::MatrixXf::Identity(5, 5)).norm() < 1e-4f);
    // 12x5: orthonormal columns
    const Eigen::MatrixXf w1 = n1.Weight(1);
    QVERIFY((w1.transpose() * w1 - 0.25f * Eigen::MatrixXf::Identity(5, 5)).norm() < 1e-4f);
    QVERIFY(n1.Bias(0).isZero());
  }

  void rejectsBadShapes() {
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, Mlp(0, {3}, {Activation::kTanh}));
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, Mlp(2, {3, 1}, {Activation::kTanh}));
    Mlp net = HandNet(Activation::kTanh);
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, net.SetParameters(Eigen::VectorXf(12)));
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, net.Forward(Eigen::MatrixXf(3, 1)));
  }

  void singleSampleForwardDoesNotAllocate() {
    // the deployment size: 116 inputs, 512-512 tanh, 60 outputs
    std::mt19937_64 rng(1);
    GaussianPolicy policy(116, 60, GaussianPolicy::Options{}, rng);
    RunningNormalizer normalizer(116);
    normalizer.Update(Eigen::MatrixXf::Random(116, 10));
    const PolicyModel model(1, policy, normalizer);
    Mlp::Workspace ws = policy.MakeWorkspace();
    PolicyModel::Workspace model_ws = model.MakeWorkspace();
    const Eigen::VectorXf obs = Eigen::VectorXf::Random(116);
    Eigen::VectorXf action(60);
    std::mt19937_64 sample_rng(2);

    {
      // the counter sees Eigen's malloc: the test can fail
      exo::test::AllocationScope probe;
      Eigen::VectorXf temporary = Eigen::VectorXf::Zero(1000);
      QVERIFY(temporary.size() == 1000 && probe.count() > 0);
    }
    exo::test::AllocationScope scope;
    float sum = 0;
    for (int i = 0; i < 10; ++i) {
      sum += policy.mean_network().ForwardOne(obs, ws)[0];
      policy.Sample(obs, sample_rng, ws, action);
      sum += model.Act(obs.data(), model_ws)[0];
      normalizer.Normalize(obs.data(), model_ws.normalized.data());
    }
    QCOMPARE(scope.count(), 0L);
    QVERIFY(std::isfinite(sum));
  }
};

}  // namespace exo

QTEST_APPLESS_MAIN(exo::MlpTest)
#include "mlp_test.moc"
