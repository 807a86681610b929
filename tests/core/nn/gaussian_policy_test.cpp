// Tests of core/nn/gaussian_policy.h: log-prob and its gradient, KL, entropy, sampling, and the
// analytic Fisher-vector product against an explicit Fisher matrix built from Jacobians.

#include "core/nn/gaussian_policy.h"

#include <QtTest>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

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

// a tiny policy with non-trivial log-std and biases
GaussianPolicy TinyPolicy(std::mt19937_64& rng) {
  GaussianPolicy::Options options;
  options.hidden = {5};
  options.output_gain = 1.0f;
  GaussianPolicy policy(3, 2, options, rng);
  Eigen::VectorXf p = policy.Parameters();
  p += 0.1f * RandomMatrix(p.size(), 1, rng);
  p.tail(2) << -0.3f, 0.2f;
  policy.SetParameters(p);
  return policy;
}

}  // namespace

class GaussianPolicyTest : public QObject {
  Q_OBJECT

 private slots:
  void logProbMatchesClosedForm() {
    std::mt19937_64 rng(1);
    GaussianPolicy policy = TinyPolicy(rng);
    Eigen::MatrixXf mean(2, 1);
    mean << 0.5f, -1.0f;
    Eigen::MatrixXf action(2, 1);
    action << 0.8f, -1.5f;
    const double s0 = -0.3;
    const double s1 = 0.2;
    const double expected = -0.5 * std::pow(0.3 / std::exp(s0), 2) - s0 -
                            0.5 * std::pow(0.5 / std::exp(s1), 2) - s1 -
                            std::log(2.0 * std::numbers::pi);
    QVERIFY(std::abs(policy.LogProb(mean, action)[0] - expected) < 1e-6);
  }

  void logProbGradientMatchesFiniteDifferences() {
    std::mt19937_64 rng(2);
    GaussianPolicy policy = TinyPolicy(rng);
    const Eigen::MatrixXf obs = RandomMatrix(3, 7, rng);
    const Eigen::MatrixXf actions = RandomMatrix(2, 7, rng);
    const Eigen::VectorXd weights = RandomMatrix(7, 1, rng).cast<double>();
    auto objective = [&](const Eigen::VectorXf& p) {
      policy.SetParameters(p);
      return policy.LogProb(policy.ForwardMean(obs), actions).dot(weights);
    };
    const Eigen::VectorXf p = policy.Parameters();
    policy.ForwardMean(obs);
    const Eigen::VectorXf grad = policy.LogProbGradient(actions, weights);
    QCOMPARE(grad.size(), p.size());
    const float h = 1e-2f;
    for (Eigen::Index k = 0; k < p.size(); ++k) {
      Eigen::VectorXf up = p;
      up[k] += h;
      Eigen::VectorXf down = p;
      down[k] -= h;
      const double numeric = (objective(up) - objective(down)) / (2.0 * h);
      const bool is_log_std = k >= p.size() - 2;
      QVERIFY2(std::abs(grad[k] - numeric) <= 2e-3 + 1e-2 * std::abs(numeric),
               ((is_log_std ? "log-std " : "mean parameter ") + std::to_string(k) + ": " +
                std::to_string(grad[k]) + " vs " + std::to_string(numeric))
                   .c_str());
    }
    QVERIFY(std::abs(grad.tail(2)[0]) > 1e-2);  // the log-std entries are exercised
  }

  void klAndEntropyMatchClosedForm() {
    Eigen::MatrixXf m0(1, 2);
    m0 << 0.0f, 3.0f;
    Eigen::MatrixXf m1(1, 2);
    m1 << 1.0f, 3.0f;
    Eigen::VectorXf s0(1);
    s0 << 0.0f;
    Eigen::VectorXf s1(1);
    s1 << std::log(2.0f);
    QCOMPARE(GaussianPolicy::MeanKl(m0, s0, m0, s0), 0.0);
    // column 0: log 2 + (1 + 1) / 8 - 1/2; column 1: log 2 + 1/8 - 1/2
    const double expected = std::log(2.0) + 0.25 - 0.5 + (std::log(2.0) + 0.125 - 0.5);
    QVERIFY(std::abs(GaussianPolicy::MeanKl(m0, s0, m1, s1) - expected / 2) < 1e-6);

    std::mt19937_64 rng(3);
    GaussianPolicy policy = TinyPolicy(rng);  // log-std (-0.3, 0.2)
    const double entropy = -0.1 + std::log(2.0 * std::numbers::pi * std::numbers::e);
    QVERIFY(std::abs(policy.Entropy() - entropy) < 1e-6);
  }

  void samplesHaveThePolicyMoments() {
    std::mt19937_64 rng(4);
    const GaussianPolicy policy = TinyPolicy(rng);
    Mlp::Workspace ws = policy.MakeWorkspace();
    const Eigen::VectorXf obs = Eigen::VectorXf::Constant(3, 0.5f);
    const Eigen::VectorXf mean = policy.Act(obs, ws);
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(2);
    Eigen::VectorXd sum_sq = Eigen::VectorXd::Zero(2);
    Eigen::VectorXf a(2);
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      policy.Sample(obs, rng, ws, a);
      const Eigen::VectorXd d = (a - mean).cast<double>();
      sum += d;
      sum_sq += d.cwiseProduct(d);
    }
    const Eigen::VectorXd sigma = (sum_sq / n).cwiseSqrt();
    QVERIFY((sum / n).cwiseAbs().maxCoeff() < 0.03);
    QVERIFY(std::abs(sigma[0] - std::exp(-0.3)) < 0.02);
    QVERIFY(std::abs(sigma[1] - std::exp(0.2)) < 0.03);
  }

  void fisherVectorProductMatchesExplicitFisher() {
    std::mt19937_64 rng(5);
    GaussianPolicy policy = TinyPolicy(rng);
    const int n = 4;
    const Eigen::MatrixXf obs = RandomMatrix(3, n, rng);
    Mlp& net = policy.mean_network();
    const Eigen::Index pm = net.NumParameters();
    const Eigen::Index p = policy.NumParameters();

    // explicit F = blockdiag((1/N) Σ_i J_iᵀ diag(1/σ²) J_i, 2 I); rows of J_i by reverse mode
    net.Forward(obs);
    const Eigen::VectorXd inv_var = (-2.0 * policy.log_std().cast<double>()).array().exp();
    Eigen::MatrixXd fisher = Eigen::MatrixXd::Zero(p, p);
    for (int i = 0; i < n; ++i) {
      Eigen::MatrixXd jacobian(2, pm);
      for (int j = 0; j < 2; ++j) {
        Eigen::MatrixXf seed = Eigen::MatrixXf::Zero(2, n);
        seed(j, i) = 1.0f;
        net.ZeroGradient();
        net.Backward(seed);
        jacobian.row(j) = net.Gradient().cast<double>().transpose();
      }
      fisher.topLeftCorner(pm, pm) += jacobian.transpose() * inv_var.asDiagonal() * jacobian / n;
    }
    fisher.bottomRightCorner(2, 2) = 2.0 * Eigen::MatrixXd::Identity(2, 2);

    policy.ForwardMean(obs);
    const Eigen::VectorXf u = RandomMatrix(p, 1, rng);
    const Eigen::VectorXf v = RandomMatrix(p, 1, rng);
    const Eigen::VectorXf fu = policy.FisherVectorProduct(u);
    const Eigen::VectorXf fv = policy.FisherVectorProduct(v);
    const Eigen::VectorXd expected = fisher * v.cast<double>();
    const double error = (fv.cast<double>() - expected).norm();
    QVERIFY2(error < 1e-5 * expected.norm(),
             (std::to_string(error) + " vs |Fv| " + std::to_string(expected.norm())).c_str());
    const double ufv = u.cast<double>().dot(fv.cast<double>());
    const double vfu = v.cast<double>().dot(fu.cast<double>());
    QVERIFY2(std::abs(ufv - vfu) < 1e-5 * std::abs(ufv),
             (std::to_string(ufv) + " vs " + std::to_string(vfu)).c_str());
    QVERIFY(v.cast<double>().dot(fv.cast<double>()) > 0);  // positive semi-definite
  }

  void fisherIsTheKlCurvature() {
    // independent of the formula: KL(θ || θ + h v) = ½ h² vᵀ F v + O(h³)
    std::mt19937_64 rng(6);
    GaussianPolicy policy = TinyPolicy(rng);
    const Eigen::MatrixXf obs = RandomMatrix(3, 9, rng);
    const Eigen::VectorXf p = policy.Parameters();
    const Eigen::VectorXf v = RandomMatrix(p.size(), 1, rng);
    const Eigen::MatrixXf mean0 = policy.ForwardMean(obs);
    const Eigen::VectorXf fv = policy.FisherVectorProduct(v);
    const Eigen::VectorXf s0 = policy.log_std();
    const double h = 1e-2;
    policy.SetParameters(p + static_cast<float>(h) * v);
    const Eigen::MatrixXf mean1 = policy.ForwardMean(obs);
    const double kl = GaussianPolicy::MeanKl(mean0, s0, mean1, policy.log_std());
    const double quadratic = 0.5 * h * h * v.dot(fv);
    QVERIFY2(std::abs(kl - quadratic) < 0.05 * quadratic,
             (std::to_string(kl) + " vs " + std::to_string(quadratic)).c_str());
  }
};

}  // namespace exo

QTEST_APPLESS_MAIN(exo::GaussianPolicyTest)
#include "gaussian_policy_test.moc"
