// Cost of the TRPO update at the trained policy's size: 116 observations (spec v4), 512-512
// tanh policy with 60 outputs, 256-256 value network, 6000-step batch, FVPs on
// TrpoConfig::fvp_fraction of it. The argument of a policy benchmark is the number of threads of
// its batch passes (TrpoConfig::update_threads, SplitPolicy); the value fit has one.
//
// Figure to reach (issue "training at the speed of the physics"): the policy step plus the value
// fit in at most 30 % of an iteration, i.e. a small fraction of the ~0.38 s the two rollout
// workers need for 6000 steps. Run: `build/bench/trpo_update_bench`; the end-to-end figure is
// `exobalance-lab train --profile` (docs/decisions/trpo-update-speed.md).

#include <benchmark/benchmark.h>

#include <random>

#include "core/learn/split_policy.h"
#include "core/learn/trpo_update.h"

namespace exo {
namespace {

constexpr int kObs = 116;
constexpr int kAct = 60;
constexpr int kBatch = 6000;

Eigen::MatrixXf Random(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  std::normal_distribution<float> normal(0.0f, 1.0f);
  Eigen::MatrixXf m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    m.data()[i] = normal(rng);
  }
  return m;
}

struct Problem {
  std::mt19937_64 rng{1};
  GaussianPolicy policy{kObs, kAct, GaussianPolicy::Options{}, rng};
  Eigen::MatrixXf observations = Random(kObs, kBatch, rng);
  Eigen::MatrixXf actions = Random(kAct, kBatch, rng) * 0.37f;
  Eigen::VectorXd advantages = Random(kBatch, 1, rng).cast<double>();
};

int Threads(const benchmark::State& state) { return static_cast<int>(state.range(0)); }

void BM_FisherVectorProduct(benchmark::State& state) {
  Problem p;
  SplitPolicy split(p.policy, Threads(state));
  const auto n = static_cast<Eigen::Index>(kBatch * TrpoConfig{}.fvp_fraction);
  split.ForwardMean(p.observations.leftCols(n));
  const Eigen::VectorXf v = Random(p.policy.NumParameters(), 1, p.rng);
  for (auto _ : state) {
    benchmark::DoNotOptimize(split.FisherVectorProduct(v).data());
  }
}
BENCHMARK(BM_FisherVectorProduct)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PolicyGradient(benchmark::State& state) {
  Problem p;
  SplitPolicy split(p.policy, Threads(state));
  const Eigen::VectorXd weights = p.advantages / double{kBatch};
  for (auto _ : state) {
    split.ForwardMean(p.observations);
    benchmark::DoNotOptimize(split.LogProbGradient(p.actions, weights).data());
  }
}
BENCHMARK(BM_PolicyGradient)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_TrpoPolicyStep(benchmark::State& state) {
  Problem p;
  TrpoConfig config;
  config.update_threads = Threads(state);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        TrpoPolicyStep(p.policy, p.observations, p.actions, p.advantages, config, 3).kl);
  }
}
BENCHMARK(BM_TrpoPolicyStep)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

void BM_ValueFit(benchmark::State& state) {
  Problem p;
  const TrpoConfig config;
  ValueNetwork value(kObs, ValueNetwork::Options{}, p.rng);
  Adam adam(value.network().NumParameters(), {});
  for (auto _ : state) {
    benchmark::DoNotOptimize(FitValue(value, adam, p.observations, p.advantages,
                                      config.value_epochs, config.value_minibatch, 1));
  }
}
BENCHMARK(BM_ValueFit)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
}  // namespace exo

BENCHMARK_MAIN();
