// Tests of core/learn/rollout.h with a scripted environment: episode ends, bootstrap
// observations, episode statistics, time limit, determinism and concatenation.

#include "core/learn/rollout.h"

#include <QtTest>
#include <random>
#include <vector>

namespace exo {
namespace {

// observation = (step in episode, seed % 100); reward 1 per step; terminates after 3 steps in
// even episodes, truncates after 4 in odd ones (episode parity from the reset count)
class ScriptedEnvironment final : public Environment {
 public:
  std::size_t ObservationSize() const override { return 2; }
  std::size_t ActionSize() const override { return 1; }
  void Reset(uint64_t seed, float* observation) override {
    step_ = 0;
    odd_ = (resets_++ % 2) == 1;
    seed_tag_ = static_cast<float>(seed % 100);
    Observe(observation);
  }
  StepResult Step(const float* action, float* observation) override {
    actions.push_back(action[0]);
    ++step_;
    Observe(observation);
    StepResult r;
    r.reward = 1.0;
    r.terminated = !odd_ && step_ == 3;
    r.truncated = odd_ && step_ == 4;
    return r;
  }
  std::vector<float> actions;

 private:
  void Observe(float* observation) const {
    observation[0] = static_cast<float>(step_);
    observation[1] = seed_tag_;
  }
  int step_ = 0;
  int resets_ = 0;
  bool odd_ = false;
  float seed_tag_ = 0;
};

GaussianPolicy SmallPolicy() {
  std::mt19937_64 rng(1);
  GaussianPolicy::Options options;
  options.hidden = {4};
  return GaussianPolicy(2, 1, options, rng);
}

}  // namespace

class RolloutTest : public QObject {
  Q_OBJECT

 private slots:
  void marksEpisodeEndsAndBootstraps() {
    ScriptedEnvironment env;
    const GaussianPolicy policy = SmallPolicy();
    const RunningNormalizer normalizer(2, 100.0f);  // empty: identity up to the clip
    // episodes: 3 (terminated), 4 (truncated), 3 (terminated), then 2 steps cut by the batch
    const RolloutBatch b = CollectRollout(env, policy, normalizer, {12, 0, 5});
    QCOMPARE(b.size(), Eigen::Index{12});
    const std::vector<StepEnd> expected = {
        StepEnd::kNone, StepEnd::kNone,       StepEnd::kTerminated, StepEnd::kNone,
        StepEnd::kNone, StepEnd::kNone,       StepEnd::kTruncated,  StepEnd::kNone,
        StepEnd::kNone, StepEnd::kTerminated, StepEnd::kNone,       StepEnd::kTruncated};
    QVERIFY(b.ends == expected);
    QVERIFY((b.truncated_steps == std::vector<Eigen::Index>{6, 11}));
    // the bootstrap observation is the one after the truncated step (step 4 and step 2)
    QCOMPARE(b.bootstrap_observations.cols(), Eigen::Index{2});
    QCOMPARE(b.bootstrap_observations(0, 0), 4.0f);
    QCOMPARE(b.bootstrap_observations(0, 1), 2.0f);
    // the observation stored for a step is the one the action was chosen on
    QCOMPARE(b.observations(0, 3), 0.0f);
    QCOMPARE(b.observations(0, 6), 3.0f);
    // the cut episode is not reported
    QVERIFY((b.episode_lengths == std::vector<int>{3, 4, 3}));
    QVERIFY((b.episode_returns == std::vector<double>{3, 4, 3}));
    QCOMPARE(b.raw_statistics.count(), 12.0);
    // each episode has its own reset seed
    QVERIFY(b.observations(1, 0) != b.observations(1, 3) ||
            b.observations(1, 3) != b.observations(1, 7));
  }

  void timeLimitTruncates() {
    ScriptedEnvironment env;
    const GaussianPolicy policy = SmallPolicy();
    const RolloutBatch b = CollectRollout(env, policy, RunningNormalizer(2), {6, 2, 5});
    const std::vector<StepEnd> expected = {StepEnd::kNone, StepEnd::kTruncated,
                                           StepEnd::kNone, StepEnd::kTruncated,
                                           StepEnd::kNone, StepEnd::kTruncated};
    QVERIFY(b.ends == expected);
    QVERIFY((b.episode_lengths == std::vector<int>{2, 2, 2}));
  }

  void deterministicForASeed() {
    const GaussianPolicy policy = SmallPolicy();
    ScriptedEnvironment e1;
    ScriptedEnvironment e2;
    ScriptedEnvironment e3;
    const RolloutBatch a = CollectRollout(e1, policy, RunningNormalizer(2), {20, 0, 9});
    const RolloutBatch b = CollectRollout(e2, policy, RunningNormalizer(2), {20, 0, 9});
    const RolloutBatch c = CollectRollout(e3, policy, RunningNormalizer(2), {20, 0, 10});
    QVERIFY(a.actions == b.actions && a.observations == b.observations);
    QVERIFY(a.actions != c.actions);
    QVERIFY(e1.actions == e2.actions);
  }

  void concatenatesInOrder() {
    const GaussianPolicy policy = SmallPolicy();
    ScriptedEnvironment e1;
    ScriptedEnvironment e2;
    const RolloutBatch a = CollectRollout(e1, policy, RunningNormalizer(2), {5, 0, 1});
    const RolloutBatch b = CollectRollout(e2, policy, RunningNormalizer(2), {7, 0, 2});
    const RolloutBatch all = ConcatenateRollouts({a, b});
    QCOMPARE(all.size(), Eigen::Index{12});
    QVERIFY(all.actions.leftCols(5) == a.actions && all.actions.rightCols(7) == b.actions);
    std::vector<Eigen::Index> truncated = a.truncated_steps;
    for (Eigen::Index i : b.truncated_steps) {
      truncated.push_back(i + 5);
    }
    QVERIFY(all.truncated_steps == truncated);
    QCOMPARE(all.bootstrap_observations.cols(), static_cast<Eigen::Index>(truncated.size()));
    QCOMPARE(all.raw_statistics.count(), 12.0);
    QCOMPARE(all.episode_returns.size(), a.episode_returns.size() + b.episode_returns.size());
  }
};

}  // namespace exo

QTEST_APPLESS_MAIN(exo::RolloutTest)
#include "rollout_test.moc"
