// Tests of core/learn/recognizer_training.h against the persistence baseline (issue 23) and of
// the spec-v3 compliance inputs it trains on (core/control/recognizer_input.h): the strap force
// carried one step ahead at the joint's velocity, the feature layout, samples without
// velocities refused, persistence's confusion counts and "beats", a network trained on
// strap-law transitions beating persistence where persistence must fail, and which older
// model files still load.

#include <QTemporaryDir>
#include <QtTest>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>

#include "core/control/optimal_gait_controller.h"
#include "core/learn/recognizer_training.h"
#include "core/sim/mujoco_handles.h"

namespace exo {
namespace {

using Kind = SupervisedModel::Kind;

// a loaded right thigh at hip angle `theta` (rad) and velocity `qd` (rad/s), force (fx, 0, fz)
RecognizerInput LoadedThigh(double theta, double qd, double fx, double fz = 0) {
  RecognizerInput in;
  in.q[kExoJointIndex[0]] = theta;
  in.segment_centre = SegmentCentresFromAngles(in.q);
  in.exo_qd[0] = qd;
  in.force = {fx, 0, fz};
  in.force_leg = ForceLeg::kRightThigh;
  in.force_f_max = kFMaxHipN;
  return in;
}

// a model of `kind` and spec `spec` with zero weights, the shape the code expects of spec v3
SupervisedModel ZeroModel(Kind kind, uint32_t spec) {
  const int inputs = kind == Kind::kBalance ? kBalanceFeatureCount : kComplianceFeatureCount;
  const int outputs = kind == Kind::kBalance ? 2 : 1;
  Mlp net(inputs, {outputs}, {Activation::kLinear});
  net.SetParameters(Eigen::VectorXf::Zero(net.NumParameters()));
  return SupervisedModel(kind, spec, std::move(net), RunningNormalizer(inputs),
                         Eigen::VectorXf::Ones(outputs));
}

}  // namespace

class RecognizerTrainingTest : public QObject {
  Q_OBJECT
 private slots:
  void strapForceAheadFollowsTheStrapLaw() {
    // the thigh swings back (x decreases) at 1 rad/s while the aim lies ahead: the strap
    // stretches by r (sin(0.02) - sin 0) = 4.8 mm in 20 ms, k = 4000 N/m: +19.2 N
    const double r = kThighCentreRadiusM, k = kStrapStiffnessNPerM;
    const double fx = 100 + k * r * std::sin(0.02), fz = k * r * (std::cos(0.02) - 1);
    QVERIFY(std::abs(StrapForceAhead(LoadedThigh(0, 1, 100), 0.02) - std::hypot(fx, fz)) < 1e-9);
    QVERIFY(StrapForceAhead(LoadedThigh(0, 1, 100), 0.02) > 119);
    // towards the aim, the force falls ...
    QVERIFY(std::abs(StrapForceAhead(LoadedThigh(0, -1, 100), 0.02) - 80.8) < 0.05);
    // ... and ends when the centre passes the aim (F_x changes sign) or drops below f_min
    QCOMPARE(StrapForceAhead(LoadedThigh(0, -6, 100), 0.02), 0.0);
    QCOMPARE(StrapForceAhead(LoadedThigh(0, -0.9, 20), 0.02), 0.0);  // 2.7 N left
    // at rest it is the force now; it saturates at the segment's f_max; none without force
    QVERIFY(std::abs(StrapForceAhead(LoadedThigh(0.3, 0, 150, -20), 0.02) - std::hypot(150, 20)) < 1e-9);
    QCOMPARE(StrapForceAhead(LoadedThigh(0, 5, 290), 0.02), kFMaxHipN);
    RecognizerInput shank = LoadedThigh(0, 0, 0);
    shank.force_leg = ForceLeg::kLeftShank;
    shank.q[kExoJointIndex[3]] = 0.5;
    shank.exo_qd[3] = -4;  // extending: the shank centre moves forward, away from an aim behind
    shank.force = {-60, 0, 0};
    QCOMPARE(StrapForceAhead(shank, 0.02), kFMaxKneeN);
    RecognizerInput none;
    none.exo_qd = {3, 3, 3, 3};
    QCOMPARE(StrapForceAhead(none, 0.02), 0.0);
  }

  void complianceFeaturesOfSpecThree() {
    QCOMPARE(kRecognizerSpecVersion, 3u);
    QCOMPARE(kComplianceFeatureCount, 25);
    RecognizerInput in = LoadedThigh(0.2, 1.5, 120, -30);
    in.exo_qd = {1.5, -0.5, 2.0, -2.5};
    in.command = {0.1, 0.2, 0.3, 0.4};
    std::array<float, kComplianceFeatureCount> f{};
    ComplianceFeatures(in, f.data());
    QCOMPARE(f[0], 120.0f);
    QCOMPARE(f[3], 1.0f);  // right thigh one-hot
    QCOMPARE(f[kComplianceStateSize], static_cast<float>(std::hypot(120.0, 30.0)));
    for (int e = 0; e < 4; ++e) {
      QCOMPARE(f[static_cast<std::size_t>(kComplianceStateSize + 1 + e)],
               static_cast<float>(in.exo_qd[static_cast<std::size_t>(e)]));
      QCOMPARE(f[static_cast<std::size_t>(kComplianceCommandOffset + e)],
               static_cast<float>(in.command[static_cast<std::size_t>(e)]));
    }
    QCOMPARE(f[kComplianceStateSize + 5],
             static_cast<float>(StrapForceAhead(in, kStrapForceAheadS)));
    // FillRecognizerInput takes the velocities of the four exo joints from the state
    RobotState state;
    for (std::size_t e = 0; e < kExoJointCount; ++e) state.qd[kExoJointIndex[e]] = 0.5 + e;
    const ReferenceGait gait = ReferenceGait::LoadDeepMimic(DefaultGaitPath());
    RecognizerInput filled;
    FillRecognizerInput(state, {}, gait, &filled);
    QCOMPARE(filled.exo_qd, (std::array<double, 4>{0.5, 1.5, 2.5, 3.5}));
  }

  void samplesWithoutVelocitiesAreRefused() {
    std::vector<ProcessSample> samples(3);
    for (ProcessSample& s : samples) s.sets = kBalanceSet | kComplianceSet;
    samples[1].input.exo_qd[2] = std::numeric_limits<double>::quiet_NaN();
    samples[1].step = 7;
    const std::vector<int64_t> keys{5, 5, 5};
    QCOMPARE(MakeBalanceDataset(samples, keys).size(), Eigen::Index{3});  // needs none
    try {
      MakeComplianceDataset(samples, keys);
      QFAIL("a sample without velocities was accepted");
    } catch (const std::invalid_argument& e) {
      const QString what = QString::fromUtf8(e.what());
      QVERIFY2(what.contains("compliance sample 1") && what.contains("step 7") &&
                   what.contains("feature spec v3") && what.contains("dataset collect"),
               e.what());
    }
  }

  void persistenceCountsAndBeats() {
    RecognizerDataset d;
    d.abnormal = {1, 1, 0, 0, 1, 0};
    d.abnormal_now = {1, 0, 0, 1, 1, 0};
    const BinaryMetrics p = EvaluatePersistence(d, {0, 1, 2, 3, 4, 5});
    QCOMPARE(p.tp, int64_t{2});
    QCOMPARE(p.fn, int64_t{1});
    QCOMPARE(p.fp, int64_t{1});
    QCOMPARE(p.tn, int64_t{2});
    QCOMPARE(EvaluatePersistence(d, {1, 3}).fn, int64_t{1});
    BinaryMetrics better{3, 1, 2, 0};  // accuracy 5/6, recall 1
    QVERIFY(BeatsPersistence(better, p));
    BinaryMetrics same_recall{2, 0, 3, 1};  // accuracy 5/6, recall 2/3: not higher
    QVERIFY(!BeatsPersistence(same_recall, p));
    BinaryMetrics lower_accuracy{3, 3, 0, 0};  // recall 1, accuracy 1/2
    QVERIFY(!BeatsPersistence(lower_accuracy, p));
    QVERIFY(!BeatsPersistence(BinaryMetrics{0, 0, 6, 0}, BinaryMetrics{0, 1, 5, 0}));  // no abnormal
  }

  // transitions whose next force follows the strap law at the joint's velocity (plus the
  // drive's pull towards the command): persistence misses every crossing of the tolerance, a
  // network that sees the motion does not
  void networkWithTheMotionBeatsPersistence() {
    std::mt19937_64 rng(23);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<ProcessSample> samples;
    std::vector<int64_t> keys;
    for (int e = 0; e < 300; ++e) {
      for (int k = 0; k < 20; ++k) {
        ProcessSample s;
        s.episode = e;
        s.step = k;
        s.sets = kComplianceSet;
        s.input = LoadedThigh(0.4 * u(rng), 3 * u(rng), 180 + 60 * u(rng), 10 * u(rng));
        s.input.command = {0.5 * u(rng), 0, 0, 0};
        RecognizerInput pulled = s.input;
        pulled.exo_qd[0] += 2 * (s.input.command[0] - s.input.q[kExoJointIndex[0]]);
        s.force_next_n = StrapForceAhead(pulled, 0.02);
        s.force_leg_next = s.force_next_n > 0 ? ForceLeg::kRightThigh : ForceLeg::kNone;
        samples.push_back(s);
        keys.push_back(e);
      }
    }
    const RecognizerDataset c = MakeComplianceDataset(samples, keys);
    RecognizerTrainingOptions o;
    o.hidden = {64, 64};
    o.optimiser.epochs = 60;
    o.optimiser.batch_size = 64;
    const RecognizerTrainingResult r = TrainRecognizerNetwork(c, o);
    const EpisodeSplit split = SplitByEpisode(c.episode_keys, o.test_fraction, o.split_seed);
    const BinaryMetrics persistence = EvaluatePersistence(c, split.test);
    QCOMPARE(r.test_persistence.tp, persistence.tp);
    QCOMPARE(r.test_persistence.fn, persistence.fn);
    qInfo("network %.4f / %.3f, persistence %.4f / %.3f", r.test.Accuracy(), r.test.Recall(),
          persistence.Accuracy(), persistence.Recall());
    QVERIFY(persistence.Accuracy() < 0.9);  // the data are made so that "as now" fails
    QVERIFY(BeatsPersistence(r.test, persistence));
    const nlohmann::json meta = nlohmann::json::parse(r.model.metadata());
    QCOMPARE(meta.at("beats_persistence").get<bool>(), true);
    QCOMPARE(meta.at("test_persistence").at("tp").get<int64_t>(), persistence.tp);
  }

  // the balance and corrector vectors did not change in v3: their v2 files load; the
  // compliance vector did: a v2 compliance file is refused with what to do
  void olderFilesLoadWhereTheirVectorIsTheCode() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const std::string balance = dir.filePath("balance.model").toStdString();
    const std::string compliance = dir.filePath("compliance.model").toStdString();
    ZeroModel(Kind::kBalance, 2).Save(balance);
    QCOMPARE(LoadRecognizerModel(balance, Kind::kBalance)->feature_spec_version(), 2u);
    ZeroModel(Kind::kCompliance, 2).Save(compliance);
    try {
      LoadRecognizerModel(compliance, Kind::kCompliance);
      QFAIL("a spec-2 compliance file loaded");
    } catch (const std::runtime_error& e) {
      const QString what = QString::fromUtf8(e.what());
      QVERIFY2(what.contains("compliance.model") && what.contains("feature-spec mismatch (file 2, code 3)") &&
                   what.contains("train it again"),
               e.what());
    }
    ZeroModel(Kind::kCompliance, 3).Save(compliance);
    QCOMPARE(LoadRecognizerModel(compliance, Kind::kCompliance)->feature_spec_version(), 3u);
    ZeroModel(Kind::kBalance, 1).Save(balance);
    QVERIFY_THROWS_EXCEPTION(std::runtime_error, LoadRecognizerModel(balance, Kind::kBalance));
  }
};

}  // namespace exo

QTEST_APPLESS_MAIN(exo::RecognizerTrainingTest)
#include "recognizer_training_test.moc"
