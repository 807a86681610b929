// Tests of core/learn/pso.h: optimum of known functions in a box, determinism per seed, bounds
// and velocity limit respected on every iteration, early termination, pinned dimensions.

#include "core/learn/pso.h"

#include <QtTest>
#include <cmath>

namespace exo {
namespace {

// f(x) = Σ (x - c)², minimum 0 at c
PsoObjective Sphere(const Eigen::VectorXd& centre, int* calls = nullptr) {
  return [centre, calls](const Eigen::MatrixXd& x, Eigen::Ref<Eigen::VectorXd> v) {
    if (calls) ++*calls;
    v = (x.colwise() - centre).colwise().squaredNorm().transpose();
  };
}

// Rastrigin, minimum 0 at the origin, many local minima at integer points
void Rastrigin(const Eigen::MatrixXd& x, Eigen::Ref<Eigen::VectorXd> v) {
  for (Eigen::Index i = 0; i < x.cols(); ++i) {
    double f = 10.0 * static_cast<double>(x.rows());
    for (Eigen::Index d = 0; d < x.rows(); ++d) {
      f += x(d, i) * x(d, i) - 10.0 * std::cos(2 * M_PI * x(d, i));
    }
    v[i] = f;
  }
}

PsoOptions NoTermination(uint64_t seed) {
  PsoOptions o;
  o.termination_value.reset();
  o.seed = seed;
  return o;
}

}  // namespace

class PsoTest : public QObject {
  Q_OBJECT

 private slots:
  void defaultsAreTable6() {
    const PsoOptions o;
    QCOMPARE(o.particles, 100);
    QCOMPARE(o.inertia, 0.98);
    QCOMPARE(o.cognitive, 2.0);
    QCOMPARE(o.social, 2.0);
    QCOMPARE(o.max_velocity, 0.1);
    QCOMPARE(o.max_iterations, 200);
    QVERIFY(o.termination_value.has_value());
    QCOMPARE(*o.termination_value, 0.95);
  }

  void findsSphereOptimumInsideBounds_data() {
    QTest::addColumn<double>("inertia");
    QTest::addColumn<double>("c");
    QTest::addColumn<double>("tolerance");
    // Table 6's w = 0.98 barely damps the swarm: it keeps sampling at up to v_max around the
    // best point (a search, not a converging swarm); the classic w = 0.7 converges tightly
    QTest::newRow("Table 6") << 0.98 << 2.0 << 2e-2;
    QTest::newRow("w 0.7, c 1.5") << 0.7 << 1.5 << 1e-4;
  }
  void findsSphereOptimumInsideBounds() {
    QFETCH(double, inertia);
    QFETCH(double, c);
    QFETCH(double, tolerance);
    // a box of the scale of §4.1's (about 1 rad wide)
    Eigen::VectorXd lo(4), hi(4), centre(4);
    lo << -0.5, 0.0, -1.0, 0.2;
    hi << 0.5, 1.0, 0.0, 1.2;
    centre << 0.13, 0.71, -0.42, 0.9;
    PsoOptions o = NoTermination(7);
    o.inertia = inertia;
    o.cognitive = o.social = c;
    const PsoResult r = ParticleSwarm(o).Minimize(Sphere(centre), lo, hi);
    QVERIFY2((r.best_position - centre).norm() < tolerance,
             qPrintable(QString("distance %1").arg((r.best_position - centre).norm())));
    QVERIFY(r.best_value < tolerance * tolerance);
    QCOMPARE(r.iterations, 200);
    QCOMPARE(r.evaluations, int64_t{100} * 201);
    QVERIFY(!r.terminated);
    // and far better than the random initial swarm
    PsoOptions initial = o;
    initial.max_iterations = 0;
    QVERIFY(r.best_value <
            0.01 * ParticleSwarm(initial).Minimize(Sphere(centre), lo, hi).best_value);
  }

  void optimumOnTheBoundWhenOutside() {
    // the unconstrained minimum lies outside: the constrained one is the box corner
    Eigen::VectorXd lo = Eigen::VectorXd::Zero(3), hi = Eigen::VectorXd::Ones(3), c(3);
    c << 2.0, -1.0, 0.5;
    const PsoResult r = ParticleSwarm(NoTermination(3)).Minimize(Sphere(c), lo, hi);
    QVERIFY(std::abs(r.best_position[0] - 1.0) < 1e-9);
    QVERIFY(std::abs(r.best_position[1] - 0.0) < 1e-9);
    QVERIFY(std::abs(r.best_position[2] - 0.5) < 1e-3);
  }

  void findsRastriginGlobalMinimum() {
    // a box around the global minimum that holds several local minima
    PsoOptions o = NoTermination(11);
    o.inertia = 0.7;  // the classic setting for multimodal problems
    o.cognitive = o.social = 1.5;
    o.max_velocity = 0.5;
    o.max_iterations = 300;
    Eigen::VectorXd lo = Eigen::VectorXd::Constant(2, -2.5), hi = Eigen::VectorXd::Constant(2, 3.0);
    const PsoResult r = ParticleSwarm(o).Minimize(Rastrigin, lo, hi);
    QVERIFY2(r.best_position.norm() < 1e-2 && r.best_value < 1e-2,
             qPrintable(QString("best (%1, %2) = %3")
                            .arg(r.best_position[0])
                            .arg(r.best_position[1])
                            .arg(r.best_value)));
  }

  void deterministicPerSeed() {
    Eigen::VectorXd lo = Eigen::VectorXd::Constant(3, -1), hi = Eigen::VectorXd::Constant(3, 1),
                    c(3);
    c << 0.3, -0.2, 0.1;
    PsoOptions o = NoTermination(5);
    o.max_iterations = 20;
    const PsoResult a = ParticleSwarm(o).Minimize(Sphere(c), lo, hi);
    const PsoResult b = ParticleSwarm(o).Minimize(Sphere(c), lo, hi);
    QCOMPARE(a.best_value, b.best_value);  // bit for bit
    QVERIFY(a.best_position == b.best_position);
    o.seed = 6;
    const PsoResult other = ParticleSwarm(o).Minimize(Sphere(c), lo, hi);
    QVERIFY(other.best_position != a.best_position);
  }

  void respectsBoundsAndVelocityLimit_data() {
    QTest::addColumn<double>("max_velocity");
    QTest::addColumn<double>("inertia");
    QTest::newRow("Table 6") << 0.1 << 0.98;
    QTest::newRow("fast, no damping") << 0.7 << 1.2;
  }
  void respectsBoundsAndVelocityLimit() {
    QFETCH(double, max_velocity);
    QFETCH(double, inertia);
    PsoOptions o = NoTermination(9);
    o.max_velocity = max_velocity;
    o.inertia = inertia;
    o.max_iterations = 60;
    Eigen::VectorXd lo(2), hi(2), c(2);
    lo << -1.0, 0.25;
    hi << 1.0, 0.5;
    c << 5.0, -5.0;  // pulls the swarm against the walls
    double worst_v = 0, worst_out = 0;
    int observed = 0;
    Eigen::MatrixXd previous;
    double worst_step = 0;
    const PsoObserver observer = [&](int it, const Eigen::MatrixXd& x, const Eigen::MatrixXd& v) {
      ++observed;
      worst_v = std::max(worst_v, v.cwiseAbs().maxCoeff());
      worst_out = std::max(worst_out, (x.colwise() - hi).maxCoeff());
      worst_out = std::max(worst_out, (-(x.colwise() - lo)).maxCoeff());
      if (it > 0) worst_step = std::max(worst_step, (x - previous).cwiseAbs().maxCoeff());
      previous = x;
    };
    const PsoResult r = ParticleSwarm(o).Minimize(Sphere(c), lo, hi, observer);
    QCOMPARE(observed, 61);
    QVERIFY2(worst_v <= max_velocity + 1e-15, qPrintable(QString::number(worst_v)));
    QVERIFY2(worst_step <= max_velocity + 1e-12, qPrintable(QString::number(worst_step)));
    QCOMPARE(worst_out, 0.0);
    QCOMPARE(r.best_position[0], 1.0);
    QCOMPARE(r.best_position[1], 0.25);
  }

  void terminationValueStopsEarly() {
    // maximise 1 - |x - c|²: the value 0.95 is reached long before 200 iterations
    Eigen::VectorXd lo = Eigen::VectorXd::Zero(4), hi = Eigen::VectorXd::Ones(4);
    const Eigen::VectorXd c = Eigen::VectorXd::Constant(4, 0.5);
    int calls = 0;
    const PsoObjective f = [&](const Eigen::MatrixXd& x, Eigen::Ref<Eigen::VectorXd> v) {
      ++calls;
      v = 1.0 - (x.colwise() - c).colwise().squaredNorm().transpose().array();
    };
    PsoOptions o;  // Table 6: termination 0.95
    o.seed = 2;
    const PsoResult r = ParticleSwarm(o).Maximize(f, lo, hi);
    QVERIFY(r.terminated);
    QVERIFY(r.best_value >= 0.95);
    QVERIFY2(r.iterations < 200, qPrintable(QString::number(r.iterations)));
    QCOMPARE(calls, r.iterations + 1);
    QCOMPARE(r.evaluations, int64_t{100} * calls);
    // an unreachable value runs all iterations
    o.termination_value = 2.0;
    const PsoResult all = ParticleSwarm(o).Maximize(f, lo, hi);
    QVERIFY(!all.terminated);
    QCOMPARE(all.iterations, 200);
  }

  void pinnedDimensionStaysPut() {
    // §4.1's box is degenerate where X and Y agree
    Eigen::VectorXd lo(2), hi(2), c(2);
    lo << 0.3, -1.0;
    hi << 0.3, 1.0;
    c << 0.0, 0.4;
    const PsoResult r = ParticleSwarm(NoTermination(4)).Minimize(Sphere(c), lo, hi);
    QCOMPARE(r.best_position[0], 0.3);
    QVERIFY(std::abs(r.best_position[1] - 0.4) < 1e-3);
  }

  void nanObjectiveNeverWins() {
    Eigen::VectorXd lo = Eigen::VectorXd::Constant(1, -1.0), hi = Eigen::VectorXd::Constant(1, 1.0);
    const PsoObjective f = [](const Eigen::MatrixXd& x, Eigen::Ref<Eigen::VectorXd> v) {
      for (Eigen::Index i = 0; i < x.cols(); ++i) v[i] = x(0, i) > 0 ? std::nan("") : x(0, i);
    };
    const PsoResult r = ParticleSwarm(NoTermination(1)).Maximize(f, lo, hi);
    QVERIFY(std::isfinite(r.best_value));
    QVERIFY(r.best_position[0] <= 0);
    QVERIFY(r.best_position[0] > -1e-3);
  }

  void rejectsBadOptionsAndBounds() {
    PsoOptions o;
    o.particles = 0;
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, ParticleSwarm{o});
    o = PsoOptions{};
    o.max_velocity = 0;
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, ParticleSwarm{o});
    Eigen::VectorXd lo = Eigen::VectorXd::Ones(2), hi = Eigen::VectorXd::Zero(2);
    const ParticleSwarm swarm{PsoOptions{}};
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, swarm.Maximize(Rastrigin, lo, hi));
    QVERIFY_THROWS_EXCEPTION(
        std::invalid_argument,
        swarm.Maximize(Rastrigin, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(3)));
  }
};

}  // namespace exo

QTEST_APPLESS_MAIN(exo::PsoTest)
#include "pso_test.moc"
