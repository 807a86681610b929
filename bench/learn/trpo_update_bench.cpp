// Cost of the TRPO update at the paper's size (Table 1, Table 10): 78 observations, 512-512 tanh
// policy with 60 outputs, 256-256 value network, 6000-step batch, FVP on 20 % of it.
//
// Figure to reach: one full update (gradient + 10 CG iterations + line search + value fit)
// under the ~2.4 s the two workers need to collect the 6000 steps (~2.5 k steps/s per core,
// DESIGN.md), so that rollouts, not updates, bound training. Run:
// `build/bench/trpo_update_bench`.
// Measured 2026-12 here (2 shared cores, load ~4.5, CPU time): FVP on 1200 samples 92 ms,
// policy gradient on 6000 537 ms, whole policy step 1.75 s, value fit (5 epochs) 0.47 s —
// about 2.2 s CPU per update, single-threaded; wall time was ~2.5x that under contention.
// With -march=native (EXO_NATIVE_ARCH, the default since; AVX-512), beside a training run: FVP
// 31 ms, gradient 186 ms, policy step 0.74 s, value fit 0.14 s CPU — 0.9 s per update, and the
// training command went from 2 200 to 4 400 steps/s.

#include <benchmark/benchmark.h>

#include <random>

#include "core/learn/trpo_update.h"

namespace exo {
namespace {

constexpr int kObs = 78;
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

void BM_FisherVectorProduct(benchmark::State& state) {
  Problem p;
  const Eigen::Index n = kBatch / 5;
  p.policy.ForwardMean(p.observations.leftCols(n));
  const Eigen::VectorXf v = Random(p.policy.NumParameters(), 1, p.rng);
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.policy.FisherVectorProduct(v).data());
  }
}
BENCHMARK(BM_FisherVectorProduct)->Unit(benchmark::kMillisecond);

void BM_PolicyGradient(benchmark::State& state) {
  Problem p;
  for (auto _ : state) {
    p.policy.ForwardMean(p.observations);
    benchmark::DoNotOptimize(
        p.policy.LogProbGradient(p.actions, p.advantages / double{kBatch}).data());
  }
}
BENCHMARK(BM_PolicyGradient)->Unit(benchmark::kMillisecond);

void BM_TrpoPolicyStep(benchmark::State& state) {
  Problem p;
  const TrpoConfig config;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        TrpoPolicyStep(p.policy, p.observations, p.actions, p.advantages, config, 3).kl);
  }
}
BENCHMARK(BM_TrpoPolicyStep)->Unit(benchmark::kMillisecond)->Iterations(2);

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
BENCHMARK(BM_ValueFit)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
}  // namespace exo

BENCHMARK_MAIN();
