// Tests of core/learn/trpo_trainer.h on a MuJoCo point mass: learning, determinism, exact
// resume from a checkpoint, export and curriculum hand-over.

#include "core/learn/trpo_trainer.h"

#include <QtTest>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "tests/core/learn/point_mass_env.h"

namespace exo {
namespace {

TrpoConfig SmallConfig(uint64_t seed) {
  TrpoConfig config;
  config.batch_steps = 2000;
  config.workers = 2;
  config.policy_hidden = {32, 32};
  config.value_hidden = {32, 32};
  config.value_learning_rate = 3e-3;
  config.initial_log_std = -0.5f;
  config.max_episode_steps = 0;  // the environment truncates at 50 steps
  config.max_kl = 0.02;
  config.seed = seed;
  config.observation_spec_version = 7;
  return config;
}

TrpoTrainer::EnvironmentFactory PointMassFactory() {
  return [](int) { return std::make_unique<test::PointMassEnvironment>(); };
}

// the point mass with two more observations appended (an observation-spec upgrade)
class WiderPointMass final : public Environment {
 public:
  std::size_t ObservationSize() const override { return inner_.ObservationSize() + 2; }
  std::size_t ActionSize() const override { return inner_.ActionSize(); }
  void Reset(uint64_t seed, float* observation) override {
    inner_.Reset(seed, observation);
    Append(observation);
  }
  StepResult Step(const float* action, float* observation) override {
    const StepResult r = inner_.Step(action, observation);
    Append(observation);
    return r;
  }

 private:
  void Append(float* observation) const {
    observation[inner_.ObservationSize()] = 0.7f;
    observation[inner_.ObservationSize() + 1] = -0.3f;
  }
  test::PointMassEnvironment inner_;
};

// the statistics that must be reproducible (not the timings)
bool SameStats(const IterationStats& a, const IterationStats& b) {
  auto same = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  return a.iteration == b.iteration && a.total_steps == b.total_steps &&
         same(a.mean_episode_return, b.mean_episode_return) &&
         same(a.mean_episode_length, b.mean_episode_length) &&
         a.episodes_finished == b.episodes_finished && a.kl == b.kl && a.entropy == b.entropy &&
         a.surrogate_improvement == b.surrogate_improvement && same(a.value_loss, b.value_loss) &&
         a.step_accepted == b.step_accepted;
}

bool SameState(const TrpoTrainer& a, const TrpoTrainer& b) {
  return a.policy().Parameters() == b.policy().Parameters() &&
         a.value().network().Parameters() == b.value().network().Parameters() &&
         a.value_optimizer().first_moment() == b.value_optimizer().first_moment() &&
         a.value_optimizer().second_moment() == b.value_optimizer().second_moment() &&
         a.normalizer().mean() == b.normalizer().mean() &&
         a.normalizer().sum_squared_deviations() == b.normalizer().sum_squared_deviations() &&
         a.iteration() == b.iteration() && a.total_steps() == b.total_steps();
}

QString Describe(const IterationStats& s) {
  return QString("it %1 return %2 len %3 eps %4 kl %5 H %6 vloss %7")
      .arg(s.iteration)
      .arg(s.mean_episode_return)
      .arg(s.mean_episode_length)
      .arg(s.episodes_finished)
      .arg(s.kl)
      .arg(s.entropy)
      .arg(s.value_loss);
}

}  // namespace

class TrpoTrainerTest : public QObject {
  Q_OBJECT

 private slots:
  void init() { QVERIFY(dir_.isValid()); }

  void improvesTheReturn() {
    TrpoTrainer trainer(SmallConfig(1), PointMassFactory());
    QCOMPARE(trainer.ObservationSize(), 4);
    QCOMPARE(trainer.ActionSize(), 2);
    std::vector<IterationStats> stats;
    const int iterations = 30;
    for (int i = 0; i < iterations; ++i) {
      stats.push_back(trainer.Iterate());
      qInfo().noquote() << Describe(stats.back()) << "steps/s" << stats.back().steps_per_second;
    }
    const double first = stats[0].mean_episode_return;
    const double last =
        (stats[iterations - 3].mean_episode_return + stats[iterations - 2].mean_episode_return +
         stats[iterations - 1].mean_episode_return) /
        3.0;
    QVERIFY2(last > first + 8.0, qPrintable(QString("first %1, last %2").arg(first).arg(last)));
    QCOMPARE(stats.back().total_steps, int64_t{iterations * 2000});
    int accepted = 0;
    for (const IterationStats& s : stats) {
      QVERIFY(s.kl <= 1.5 * 0.02);  // the line search's acceptance bound, 1.5 max_kl
      QVERIFY(s.episodes_finished > 0);
      accepted += s.step_accepted ? 1 : 0;
    }
    QVERIFY(accepted >= iterations - 3);
  }

  void sameSeedGivesIdenticalRuns() {
    TrpoTrainer a(SmallConfig(5), PointMassFactory());
    TrpoTrainer b(SmallConfig(5), PointMassFactory());
    TrpoTrainer c(SmallConfig(6), PointMassFactory());
    for (int i = 0; i < 3; ++i) {
      const IterationStats sa = a.Iterate();
      const IterationStats sb = b.Iterate();
      const IterationStats sc = c.Iterate();
      QVERIFY2(SameStats(sa, sb), qPrintable(Describe(sa) + " / " + Describe(sb)));
      QVERIFY2(!SameStats(sa, sc), "a different seed should give a different run");
    }
    QVERIFY(SameState(a, b));
  }

  void checkpointResumesExactly() {
    TrpoTrainer uninterrupted(SmallConfig(3), PointMassFactory());
    std::vector<IterationStats> reference;
    for (int i = 0; i < 3; ++i) {
      reference.push_back(uninterrupted.Iterate());
    }
    const std::string path = Path("run.exotrpo");
    {
      TrpoTrainer first(SmallConfig(3), PointMassFactory());
      first.Iterate();
      first.Iterate();
      first.SetSettings(R"({"heading-limit":"0.4"})");
      first.SaveCheckpoint(path);
    }
    // the run's settings travel with the checkpoint, readable before the environments exist
    QCOMPARE(TrpoTrainer::CheckpointSettings(path), std::string(R"({"heading-limit":"0.4"})"));
    std::unique_ptr<TrpoTrainer> resumed = TrpoTrainer::FromCheckpoint(path, PointMassFactory());
    QCOMPARE(resumed->settings(), std::string(R"({"heading-limit":"0.4"})"));
    QCOMPARE(resumed->iteration(), 2);
    QCOMPARE(resumed->total_steps(), int64_t{4000});
    QCOMPARE(resumed->config().max_kl, 0.02);
    const IterationStats third = resumed->Iterate();
    QVERIFY2(SameStats(third, reference[2]),
             qPrintable(Describe(third) + " / " + Describe(reference[2])));
    QVERIFY(SameState(*resumed, uninterrupted));
  }

  void badCheckpointIsRejected() {
    const std::string path = Path("bad.exotrpo");
    TrpoTrainer trainer(SmallConfig(1), PointMassFactory());
    trainer.ExportPolicyModel(path);  // a policy model file, not a checkpoint
    try {
      TrpoTrainer::FromCheckpoint(path, PointMassFactory());
      QFAIL("accepted a policy model file as a checkpoint");
    } catch (const std::runtime_error& e) {
      QVERIFY2(
          QString(e.what()).contains("TRPO checkpoint") && QString(e.what()).contains("bad magic"),
          e.what());
    }
  }

  void exportedModelActsLikeThePolicy() {
    TrpoTrainer trainer(SmallConfig(2), PointMassFactory());
    trainer.Iterate();
    const std::string path = Path("policy.exopolicy");
    trainer.ExportPolicyModel(path, true);
    const PolicyModel model = PolicyModel::Load(path, {7, 4, 2});
    QVERIFY(model.value().has_value());
    PolicyModel::Workspace ws = model.MakeWorkspace();
    const float raw[4] = {0.3f, -0.7f, 0.1f, 0.0f};
    float normalized[4];
    trainer.normalizer().Normalize(raw, normalized);
    Mlp::Workspace policy_ws = trainer.policy().MakeWorkspace();
    const Eigen::VectorXf expected =
        trainer.policy().Act(Eigen::Map<const Eigen::VectorXf>(normalized, 4), policy_ws);
    QVERIFY(model.Act(raw, ws) == expected);
    QVERIFY(trainer.normalizer().count() == 2000.0);
  }

  void nextStageStartsFromPreviousPolicy() {
    TrpoTrainer stage1(SmallConfig(4), PointMassFactory());
    stage1.Iterate();
    const std::string checkpoint = Path("stage1.exotrpo");
    stage1.SaveCheckpoint(checkpoint);
    TrpoConfig config2 = SmallConfig(9);
    config2.gamma = 0.99;  // as Table 10's stages 3-4
    TrpoTrainer stage2(config2, PointMassFactory());
    QVERIFY(stage2.policy().Parameters() != stage1.policy().Parameters());
    stage2.InitializeFrom(stage1.MakePolicyModel(true), TrpoTrainer::ValueInit::kKeep);
    QVERIFY(stage2.policy().Parameters() == stage1.policy().Parameters());
    QVERIFY(stage2.value().network().Parameters() == stage1.value().network().Parameters());
    QVERIFY(stage2.normalizer().mean() == stage1.normalizer().mean());
    QCOMPARE(stage2.iteration(), 0);

    TrpoTrainer stage3(config2, PointMassFactory());
    stage3.InitializeFromCheckpoint(checkpoint, TrpoTrainer::ValueInit::kReset);
    QVERIFY(stage3.policy().Parameters() == stage1.policy().Parameters());
    QVERIFY(stage3.value().network().Parameters() != stage1.value().network().Parameters());
    QCOMPARE(stage3.value_optimizer().step_count(), int64_t{0});
    QCOMPARE(stage3.Iterate().iteration, 1);
  }

  void olderSpecCheckpointIsWidened() {
    TrpoTrainer old_spec(SmallConfig(4), PointMassFactory());
    old_spec.Iterate();
    const std::string checkpoint = Path("spec7.exotrpo");
    old_spec.SaveCheckpoint(checkpoint);
    TrpoConfig config = SmallConfig(5);
    config.observation_spec_version = 8;  // appends two observations
    const auto wider = [](int) { return std::make_unique<WiderPointMass>(); };
    TrpoTrainer upgraded(config, wider);
    QCOMPARE(upgraded.InitializeFromCheckpoint(checkpoint, TrpoTrainer::ValueInit::kKeep), 4);
    QCOMPARE(upgraded.policy().ObservationSize(), 6);
    QCOMPARE(upgraded.value().ObservationSize(), 6);
    // the widened policy acts as the old one, whatever the new inputs hold
    const float raw[6] = {0.3f, -0.7f, 0.1f, 0.0f, 5.0f, -5.0f};
    float old_in[4], new_in[6];
    old_spec.normalizer().Normalize(raw, old_in);
    upgraded.normalizer().Normalize(raw, new_in);
    Mlp::Workspace ws_old = old_spec.policy().MakeWorkspace(), ws_new = upgraded.policy().MakeWorkspace();
    const Eigen::VectorXf a_old = old_spec.policy().Act(Eigen::Map<const Eigen::VectorXf>(old_in, 4), ws_old);
    const Eigen::VectorXf a_new = upgraded.policy().Act(Eigen::Map<const Eigen::VectorXf>(new_in, 6), ws_new);
    QVERIFY((a_old - a_new).cwiseAbs().maxCoeff() < 1e-6f);
    QCOMPARE(upgraded.Iterate().iteration, 1);

    // the same spec version with other sizes is a mismatch, not an upgrade
    TrpoTrainer same_spec(SmallConfig(5), wider);
    try {
      same_spec.InitializeFromCheckpoint(checkpoint, TrpoTrainer::ValueInit::kKeep);
      QFAIL("a same-spec checkpoint with 4 observations was accepted for 6");
    } catch (const std::invalid_argument& e) {
      QVERIFY2(QString(e.what()).contains("4 observations"), e.what());
    }
  }

  void rejectsBadConfig() {
    TrpoConfig config = SmallConfig(1);
    config.fvp_fraction = 0;
    try {
      TrpoTrainer trainer(config, PointMassFactory());
      QFAIL("accepted fvp_fraction = 0");
    } catch (const std::invalid_argument& e) {
      QVERIFY2(QString(e.what()).contains("fvp_fraction"), e.what());
    }
  }

 private:
  std::string Path(const std::string& name) const {
    return (std::filesystem::path(dir_.path().toStdString()) / name).string();
  }
  QTemporaryDir dir_;
};

}  // namespace exo

QTEST_APPLESS_MAIN(exo::TrpoTrainerTest)
#include "trpo_trainer_test.moc"
