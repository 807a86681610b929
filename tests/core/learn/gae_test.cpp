// Tests of core/learn/gae.h: hand-computed advantages with terminated and truncated ends.

#include "core/learn/gae.h"

#include <QtTest>
#include <cmath>
#include <vector>

namespace exo {

class GaeTest : public QObject {
  Q_OBJECT

 private slots:
  void matchesHandCalculation_data() {
    QTest::addColumn<int>("last_end");
    QTest::addColumn<QList<double>>("advantages");
    // rewards (1, 2, 3, 4), values (0.5, 1, 1.5, 2), γ = 0.9, λ = 0.8, step 1 terminates.
    // step 3 truncated with V(s') = 10: δ3 = 4 + 9 - 2 = 11, A3 = 11
    //   A2 = (3 + 0.9·2 - 1.5) + 0.72·11 = 11.22;  A1 = 2 - 1 = 1 (no bootstrap, no carry)
    //   A0 = (1 + 0.9·1 - 0.5) + 0.72·1 = 2.12
    QTest::newRow("truncated: bootstraps")
        << static_cast<int>(StepEnd::kTruncated) << QList<double>{2.12, 1.0, 11.22, 11.0};
    // step 3 terminated: A3 = 4 - 2 = 2, A2 = 3.3 + 0.72·2 = 4.74
    QTest::newRow("terminated: no bootstrap")
        << static_cast<int>(StepEnd::kTerminated) << QList<double>{2.12, 1.0, 4.74, 2.0};
  }
  void matchesHandCalculation() {
    QFETCH(int, last_end);
    QFETCH(QList<double>, advantages);
    const std::vector<double> rewards = {1, 2, 3, 4};
    Eigen::VectorXd values(4);
    values << 0.5, 1, 1.5, 2;
    Eigen::VectorXd bootstrap(4);
    bootstrap << 100, 100, 100, 10;  // only read at truncated steps
    const std::vector<StepEnd> ends = {StepEnd::kNone, StepEnd::kTerminated, StepEnd::kNone,
                                       static_cast<StepEnd>(last_end)};
    const GaeResult r = ComputeGae(rewards, values, bootstrap, ends, 0.9, 0.8);
    for (int i = 0; i < 4; ++i) {
      QVERIFY2(
          std::abs(r.advantages[i] - advantages[i]) < 1e-12,
          qPrintable(QString("step %1: %2 vs %3").arg(i).arg(r.advantages[i]).arg(advantages[i])));
      QVERIFY(std::abs(r.returns[i] - (advantages[i] + values[i])) < 1e-12);
    }
  }

  void lambdaOneGivesDiscountedReturns() {
    // λ = 1: A_i + V_i is the discounted return to the episode end (plus the bootstrap)
    const std::vector<double> rewards = {1, 1, 1, 2, 2};
    Eigen::VectorXd values(5);
    values << 0.3, -0.2, 0.7, 1.1, 0.4;
    Eigen::VectorXd bootstrap = Eigen::VectorXd::Zero(5);
    bootstrap[4] = 5;
    const std::vector<StepEnd> ends = {StepEnd::kNone, StepEnd::kNone, StepEnd::kTerminated,
                                       StepEnd::kNone, StepEnd::kTruncated};
    const GaeResult r = ComputeGae(rewards, values, bootstrap, ends, 0.5, 1.0);
    QVERIFY(std::abs(r.returns[0] - (1 + 0.5 + 0.25)) < 1e-12);
    QVERIFY(std::abs(r.returns[2] - 1) < 1e-12);
    QVERIFY(std::abs(r.returns[3] - (2 + 0.5 * 2 + 0.25 * 5)) < 1e-12);
  }

  void rejectsBadInput() {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(2);
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument,
                             ComputeGae({1, 2}, v, v, {StepEnd::kNone, StepEnd::kNone}, 0.9, 0.9));
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument,
                             ComputeGae({1}, v, v, {StepEnd::kTerminated}, 0.9, 0.9));
  }
};

}  // namespace exo

QTEST_APPLESS_MAIN(exo::GaeTest)
#include "gae_test.moc"
