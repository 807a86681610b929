// Tests of core/learn/process_collector.h in the real environment (the shipped MJCF): sampling
// periods per set, requested counts, labels of the next step, Y, determinism per seed,
// stochastic vs deterministic actions, and refused settings.

#include "core/learn/process_collector.h"

#include <QtTest>
#include <map>
#include <memory>
#include <random>
#include <vector>

namespace exo {
namespace {

class MemorySink final : public DatasetSink {
 public:
  int64_t BeginRun(const DatasetRunInfo& info) override {
    runs.push_back(info);
    return static_cast<int64_t>(runs.size());
  }
  void Write(std::span<const ProcessSample> s) override {
    samples.insert(samples.end(), s.begin(), s.end());
    ++writes;
  }
  void Flush() override { ++flushes; }
  std::vector<DatasetRunInfo> runs;
  std::vector<ProcessSample> samples;
  int writes = 0, flushes = 0;
};

std::shared_ptr<const ReferenceGait> Gait() {
  static auto gait =
      std::make_shared<const ReferenceGait>(ReferenceGait::LoadDeepMimic(DefaultGaitPath()));
  return gait;
}

PolicyModel SmallPolicy() {
  std::mt19937_64 rng(2);
  GaussianPolicy::Options o;
  o.hidden = {16};
  o.output_gain = 1.0f;
  return PolicyModel(
      kObservationSpecVersion,
      GaussianPolicy(static_cast<int>(kObservationSize), static_cast<int>(kActionSize), o, rng),
      RunningNormalizer(static_cast<int>(kObservationSize)));
}

CollectionSettings Settings(bool stochastic, uint64_t seed) {
  CollectionSettings s;
  s.run.source = ProcessSource::kTraining4;
  s.run.stochastic = stochastic;
  s.run.balance_period = 5;
  s.run.compliance_period = 3;
  s.run.seed = seed;
  s.balance_samples = 20;
  s.compliance_samples = 30;
  s.flush_every = 7;
  return s;
}

std::vector<ProcessSample> Collect(bool stochastic, uint64_t seed, MemorySink* sink_out = nullptr) {
  ExoEnvironmentConfig config;
  config.stage = Stage(4);
  ExoEnvironment env(config, Gait());
  MemorySink sink;
  CollectTransitions(env, SmallPolicy(), *Gait(), Settings(stochastic, seed), sink);
  if (sink_out) *sink_out = sink;
  return sink.samples;
}

}  // namespace

class ProcessCollectorTest : public QObject {
  Q_OBJECT

 private slots:
  void periodsAndCounts() {
    MemorySink sink;
    const std::vector<ProcessSample> s = Collect(true, 1, &sink);
    QCOMPARE(sink.runs.size(), std::size_t{1});
    QVERIFY(sink.writes >= 4);  // batches of 7
    QCOMPARE(sink.flushes, 1);
    int balance = 0, compliance = 0;
    // within an episode, consecutive samples of a set are one period apart (the counter runs
    // across episodes, so a new episode may start anywhere in the period)
    std::map<int64_t, std::vector<int>> balance_steps, compliance_steps;
    for (const ProcessSample& p : s) {
      QVERIFY(p.sets != 0);
      if (p.sets & kBalanceSet) {
        ++balance;
        balance_steps[p.episode].push_back(p.step);
      }
      if (p.sets & kComplianceSet) {
        ++compliance;
        compliance_steps[p.episode].push_back(p.step);
      }
    }
    QCOMPARE(balance, 20);
    QCOMPARE(compliance, 30);
    for (const auto& [episode, steps] : balance_steps) {
      for (std::size_t k = 1; k < steps.size(); ++k) QCOMPARE(steps[k] - steps[k - 1], 5);
    }
    for (const auto& [episode, steps] : compliance_steps) {
      for (std::size_t k = 1; k < steps.size(); ++k) QCOMPARE(steps[k] - steps[k - 1], 3);
    }
  }

  void inputsAndLabels() {
    const std::vector<ProcessSample> s = Collect(true, 2);
    for (const ProcessSample& p : s) {
      std::array<double, kExoJointCount> exo;
      for (std::size_t e = 0; e < kExoJointCount; ++e) exo[e] = p.input.q[kExoJointIndex[e]];
      QCOMPARE(p.input.nearest, Gait()->NearestPoint(exo).q);
      QVERIFY(p.force_next_n >= 0);
      QVERIFY((p.force_leg_next == ForceLeg::kNone) == (p.force_next_n == 0));
      QVERIFY(p.input.hull_points >= 0 && p.input.hull_points <= 32);
      QVERIFY(std::abs(p.time_s - 0.02 * p.step) < 1e-9);
      for (double x : p.input.command) QVERIFY(std::isfinite(x));
    }
  }

  void deterministicPerSeed() {
    const std::vector<ProcessSample> a = Collect(true, 3), b = Collect(true, 3),
                                     c = Collect(true, 4);
    QCOMPARE(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      QCOMPARE(a[i].step, b[i].step);
      QCOMPARE(a[i].input.command, b[i].input.command);
      QCOMPARE(a[i].force_next_n, b[i].force_next_n);
    }
    QVERIFY(a.front().input.command != c.front().input.command || a.front().step != c.front().step);
  }

  void stochasticDiffersFromTheMean() {
    // same seed: same episodes and offsets; only the action noise differs
    const std::vector<ProcessSample> noisy = Collect(true, 5), mean = Collect(false, 5);
    QCOMPARE(noisy.front().episode, mean.front().episode);
    QCOMPARE(noisy.front().step, mean.front().step);
    int differ = 0;
    const std::size_t n = std::min(noisy.size(), mean.size());
    for (std::size_t i = 0; i < n; ++i)
      differ += noisy[i].input.command != mean[i].input.command ? 1 : 0;
    QVERIFY(differ > 0);
  }

  void refusesSetsWithoutPeriod() {
    ExoEnvironmentConfig config;
    ExoEnvironment env(config, Gait());
    MemorySink sink;
    CollectionSettings s = Settings(true, 1);
    s.run.compliance_period = 0;
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument,
                             CollectTransitions(env, SmallPolicy(), *Gait(), s, sink));
    QVERIFY(sink.runs.empty());
  }
};

}  // namespace exo

QTEST_APPLESS_MAIN(exo::ProcessCollectorTest)
#include "process_collector_test.moc"
