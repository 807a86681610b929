// Tests of core/learn/supervised_training.h and recognizer_training.h: a classifier learns a
// separable problem, regression and L1 fit, the split by episode never puts one episode on
// both sides and is stable as the data set grows, confusion counts, and the recognizer's
// training on synthetic transitions (labels, thresholds, the model file round trip).

#include <QtTest>
#include <cmath>
#include <random>
#include <set>

#include "core/learn/recognizer_training.h"
#include "core/learn/supervised_training.h"

namespace exo {
namespace {

// two classes separated by the plane x0 + 0.5 x1 - x2 = 0.2, with a margin
void SeparableData(int n, uint64_t seed, Eigen::MatrixXf* x, Eigen::MatrixXf* t) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> g(0, 1);
  x->resize(3, n);
  t->resize(1, n);
  int k = 0;
  while (k < n) {
    const float a = g(rng), b = g(rng), c = g(rng);
    const float s = a + 0.5f * b - c - 0.2f;
    if (std::abs(s) < 0.1f) continue;
    (*x)(0, k) = a;
    (*x)(1, k) = b;
    (*x)(2, k) = c;
    (*t)(0, k) = s > 0 ? 1.0f : 0.0f;
    ++k;
  }
}

double Accuracy(Mlp& net, const Eigen::MatrixXf& x, const Eigen::MatrixXf& t) {
  const Eigen::MatrixXf y = PredictInChunks(net, x);
  int right = 0;
  for (Eigen::Index i = 0; i < x.cols(); ++i) {
    const int c = y(1, i) > y(0, i) ? 1 : 0;
    right += c == static_cast<int>(t(0, i)) ? 1 : 0;
  }
  return static_cast<double>(right) / static_cast<double>(x.cols());
}

}  // namespace

class SupervisedTest : public QObject {
  Q_OBJECT

 private slots:
  void classifierLearnsSeparableProblem() {
    Eigen::MatrixXf x, t, xt, tt;
    SeparableData(2000, 1, &x, &t);
    SeparableData(1000, 2, &xt, &tt);
    Mlp net = MakeSupervisedNetwork(3, {32, 32}, 2, 3);
    QVERIFY(Accuracy(net, xt, tt) < 0.9);  // untrained
    SupervisedOptions o;
    o.epochs = 30;
    o.batch_size = 64;
    const SupervisedReport r = TrainSupervised(net, x, t, SupervisedLoss::kSoftmaxCrossEntropy, o);
    QVERIFY(r.train_loss.back() < r.train_loss.front());
    const double acc = Accuracy(net, xt, tt);
    QVERIFY2(acc > 0.97, qPrintable(QString("held-out accuracy %1").arg(acc)));
  }

  void trainingIsDeterministic() {
    Eigen::MatrixXf x, t;
    SeparableData(300, 4, &x, &t);
    SupervisedOptions o;
    o.epochs = 3;
    o.batch_size = 32;
    Mlp a = MakeSupervisedNetwork(3, {8}, 2, 5), b = MakeSupervisedNetwork(3, {8}, 2, 5);
    TrainSupervised(a, x, t, SupervisedLoss::kSoftmaxCrossEntropy, o);
    TrainSupervised(b, x, t, SupervisedLoss::kSoftmaxCrossEntropy, o);
    QVERIFY(a.Parameters() == b.Parameters());
  }

  void regressionAndL1Fit_data() {
    QTest::addColumn<int>("loss");
    QTest::newRow("squared") << static_cast<int>(SupervisedLoss::kMeanSquared);
    QTest::newRow("absolute") << static_cast<int>(SupervisedLoss::kMeanAbsolute);
  }
  void regressionAndL1Fit() {
    QFETCH(int, loss);
    // y = (x0 - 2 x1, 0.5 x0 x1): a smooth map a ReLU network fits closely
    std::mt19937_64 rng(6);
    std::uniform_real_distribution<float> u(-1, 1);
    Eigen::MatrixXf x(2, 2000), t(2, 2000);
    for (int i = 0; i < 2000; ++i) {
      x(0, i) = u(rng);
      x(1, i) = u(rng);
      t(0, i) = x(0, i) - 2 * x(1, i);
      t(1, i) = 0.5f * x(0, i) * x(1, i);
    }
    Mlp net = MakeSupervisedNetwork(2, {64, 64}, 2, 7);
    SupervisedOptions o;
    o.epochs = 60;
    o.batch_size = 64;
    TrainSupervised(net, x, t, static_cast<SupervisedLoss>(loss), o);
    const double mae = (PredictInChunks(net, x) - t).cwiseAbs().mean();
    QVERIFY2(mae < 0.05, qPrintable(QString("mean absolute error %1").arg(mae)));
  }

  void keepsBestValidationEpoch() {
    Eigen::MatrixXf x, t, vx, vt;
    SeparableData(200, 8, &x, &t);
    SeparableData(200, 9, &vx, &vt);
    Mlp net = MakeSupervisedNetwork(3, {16}, 2, 10);
    SupervisedOptions o;
    o.epochs = 12;
    o.batch_size = 16;
    const SupervisedReport r =
        TrainSupervised(net, x, t, SupervisedLoss::kSoftmaxCrossEntropy, o, &vx, &vt);
    QCOMPARE(static_cast<int>(r.validation_loss.size()), 12);
    const auto best = std::min_element(r.validation_loss.begin(), r.validation_loss.end());
    QCOMPARE(r.best_epoch, static_cast<int>(best - r.validation_loss.begin()));
    QVERIFY(std::abs(SupervisedLossOn(net, vx, vt, SupervisedLoss::kSoftmaxCrossEntropy) - *best) <
            1e-6);
  }

  void rejectsBadClassIndex() {
    Mlp net = MakeSupervisedNetwork(3, {4}, 2, 1);
    Eigen::MatrixXf x = Eigen::MatrixXf::Zero(3, 2), t(1, 2);
    t << 0, 2;
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument,
                             TrainSupervised(net, x, t, SupervisedLoss::kSoftmaxCrossEntropy, {}));
  }

  void splitByEpisodeHasNoEpisodeOnBothSides() {
    // 500 episodes of 1-40 samples each, interleaved as collection runs write them
    std::mt19937_64 rng(12);
    std::vector<int64_t> keys;
    for (int64_t e = 0; e < 500; ++e) {
      const int n = 1 + static_cast<int>(rng() % 40);
      for (int k = 0; k < n; ++k) keys.push_back((int64_t{3} << 32) + e);
    }
    std::shuffle(keys.begin(), keys.end(), rng);
    const EpisodeSplit s = SplitByEpisode(keys, 0.2, 77);
    QCOMPARE(s.train.size() + s.test.size(), keys.size());
    std::set<int64_t> train_episodes, test_episodes;
    for (Eigen::Index i : s.train) train_episodes.insert(keys[static_cast<std::size_t>(i)]);
    for (Eigen::Index i : s.test) test_episodes.insert(keys[static_cast<std::size_t>(i)]);
    for (int64_t e : test_episodes) QVERIFY2(!train_episodes.count(e), "an episode on both sides");
    const double share = static_cast<double>(test_episodes.size()) / 500.0;
    QVERIFY2(share > 0.13 && share < 0.27, qPrintable(QString::number(share)));
    // another seed holds out other episodes
    const EpisodeSplit other = SplitByEpisode(keys, 0.2, 78);
    std::set<int64_t> other_test;
    for (Eigen::Index i : other.test) other_test.insert(keys[static_cast<std::size_t>(i)]);
    QVERIFY(other_test != test_episodes);
  }

  void splitIsStableWhenDataGrow() {
    std::vector<int64_t> keys;
    for (int64_t e = 0; e < 100; ++e) keys.push_back(e);
    const EpisodeSplit before = SplitByEpisode(keys, 0.3, 5);
    for (int64_t e = 100; e < 300; ++e) keys.push_back(e);
    const EpisodeSplit after = SplitByEpisode(keys, 0.3, 5);
    for (Eigen::Index i : before.test) {
      QVERIFY(std::find(after.test.begin(), after.test.end(), i) != after.test.end());
    }
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, SplitByEpisode(keys, 1.0, 5));
  }

  void binaryMetrics() {
    BinaryMetrics m;
    // 3 abnormal: 2 caught; 5 normal: 1 false alarm
    for (bool p : {true, true, false}) m.Add(true, p);
    for (bool p : {true, false, false, false, false}) m.Add(false, p);
    QCOMPARE(m.Total(), int64_t{8});
    QCOMPARE(m.Accuracy(), 6.0 / 8.0);
    QCOMPARE(m.Precision(), 2.0 / 3.0);
    QCOMPARE(m.Recall(), 2.0 / 3.0);
    BinaryMetrics none;
    none.Add(false, false);
    QVERIFY(std::isnan(none.Precision()));
    QVERIFY(std::isnan(none.Recall()));
    QCOMPARE(none.Accuracy(), 1.0);
  }

  void recognizerOnSyntheticTransitions() {
    // balance: imbalance next when the ZMP is ahead of the support centre by > 0.1 m;
    // compliance: f_{t+1} = |F_x| + 200 (command_right_hip - 0.0) on the right thigh
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<ProcessSample> samples;
    std::vector<int64_t> keys;
    for (int e = 0; e < 300; ++e) {
      for (int k = 0; k < 20; ++k) {
        ProcessSample s;
        s.episode = e;
        s.step = k;
        s.sets = kBalanceSet | kComplianceSet;
        s.input.zmp = {0.3 * u(rng), 0.1 * u(rng)};
        s.input.support_centre = {0.1 * u(rng), 0.0};
        s.input.hull_points = 4;
        s.input.command = {0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng) + 0.5, 0.5 * u(rng) + 0.5};
        s.balanced_next = s.input.zmp[0] - s.input.support_centre[0] < 0.1;
        s.input.force_leg = ForceLeg::kRightThigh;
        s.input.force = {150 * u(rng) + 150, 0, 0};
        s.force_next_n = std::abs(s.input.force[0] + 200 * s.input.command[0]);
        s.force_leg_next = ForceLeg::kRightThigh;
        samples.push_back(s);
        keys.push_back(e);
      }
    }
    const RecognizerDataset b = MakeBalanceDataset(samples, keys);
    const RecognizerDataset c = MakeComplianceDataset(samples, keys);
    QCOMPARE(b.size(), Eigen::Index{6000});
    QCOMPARE(b.features.rows(), Eigen::Index{kBalanceFeatureCount});
    QCOMPARE(c.features.rows(), Eigen::Index{kComplianceFeatureCount});
    RecognizerTrainingOptions o;
    o.hidden = {32, 32};
    o.optimiser.epochs = 40;
    o.optimiser.batch_size = 64;
    const RecognizerTrainingResult rb = TrainRecognizerNetwork(b, o);
    QVERIFY2(rb.test.Accuracy() > 0.95, qPrintable(QString::number(rb.test.Accuracy())));
    QVERIFY(rb.test.Recall() > 0.85);
    QVERIFY(rb.test_samples > 600 && rb.train_samples > 3000);
    const RecognizerTrainingResult rc = TrainRecognizerNetwork(c, o);
    QVERIFY2(rc.test.Accuracy() > 0.93, qPrintable(QString::number(rc.test.Accuracy())));
    QCOMPARE(rc.model.output_scale()[0], kComplianceOutputScaleN);
    // the file keeps the model and its metadata; evaluation on the split reproduces the figures
    const QString path = QDir::temp().filePath("exo_supervised_test.model");
    rc.model.Save(path.toStdString());
    const SupervisedModel loaded = SupervisedModel::Load(
        path.toStdString(), {SupervisedModel::Kind::kCompliance, kRecognizerSpecVersion, -1, -1});
    try {
      SupervisedModel::Load(path.toStdString(),
                            {SupervisedModel::Kind::kBalance, kRecognizerSpecVersion, -1, -1});
      QFAIL("a compliance file loaded as a balance model");
    } catch (const std::runtime_error& e) {
      QVERIFY2(QString(e.what()).contains("kind mismatch"), e.what());
    }
    QFile::remove(path);
    QCOMPARE(loaded.metadata(), rc.model.metadata());
    const EpisodeSplit split = SplitByEpisode(c.episode_keys, o.test_fraction, o.split_seed);
    const BinaryMetrics again = EvaluateRecognizerNetwork(loaded, c, split.test);
    QCOMPARE(again.tp, rc.test.tp);
    QCOMPARE(again.fp, rc.test.fp);
    QCOMPARE(again.tn, rc.test.tn);
    QCOMPARE(again.fn, rc.test.fn);
  }

  void complianceToleranceAndReward() {
    QCOMPARE(ComplianceToleranceN(ForceLeg::kRightThigh), 180.0);
    QCOMPARE(ComplianceToleranceN(ForceLeg::kLeftShank), 65.0);
    QVERIFY(std::isinf(ComplianceToleranceN(ForceLeg::kNone)));
    QCOMPARE(ComplianceReward(5, 300), 1.0);
    QCOMPARE(ComplianceReward(150, 300), 0.125);
    QCOMPARE(ComplianceReward(400, 300), 0.0);
    ProcessSample s;
    s.force_next_n = 100;
    s.force_leg_next = ForceLeg::kRightShank;
    QVERIFY(s.OverloadNext());
    s.force_leg_next = ForceLeg::kRightThigh;
    QVERIFY(!s.OverloadNext());
    // a shank pushed to its saturated limit is abnormal, whatever the last bit of rounding
    QVERIFY(AtOrAboveTolerance(65.0, ForceLeg::kLeftShank));
    QVERIFY(AtOrAboveTolerance(std::nextafter(65.0, 0.0), ForceLeg::kLeftShank));
    QVERIFY(!AtOrAboveTolerance(64.9, ForceLeg::kLeftShank));
    QVERIFY(AtOrAboveTolerance(180.0, ForceLeg::kRightThigh));
    QVERIFY(!AtOrAboveTolerance(1e6, ForceLeg::kNone));
  }
};

}  // namespace exo

QTEST_APPLESS_MAIN(exo::SupervisedTest)
#include "supervised_test.moc"
