// Policy single-sample forward latency: the deployment network of the BDMG — 116 observations,
// 512-512 tanh, 60 outputs — normalise + mean, as the control tick calls it.
//
// Figure to reach: <= 50 µs per call on one core of the target PC (the tick at 30-50 Hz has
// 20-33 ms, shared with the recognizer, the corrector and the simulation/drive I/O).
// Measured 2026-12 on this machine (AMD EPYC VM, 2 cores shared with other jobs, Release -O3,
// SSE2 Eigen 3.4): PolicyModel::Act 28 µs wall / 26 µs CPU (median of 5), mean network alone
// 27 µs. Under heavy contention (load 4.6 on 2 cores) wall time rose to 70-90 µs, CPU ~35 µs.
// With -march=native (EXO_NATIVE_ARCH, the default since, AVX-512): Act 19 µs wall / 18 µs CPU,
// measured beside a training run on both cores.
// Re-run: `build/bench/policy_forward_bench --benchmark_repetitions=5`.

#include <benchmark/benchmark.h>

#include <random>

#include "core/nn/model_file.h"

namespace exo {
namespace {

PolicyModel DeploymentModel() {
  std::mt19937_64 rng(1);
  GaussianPolicy::Options options;  // 512-512 tanh (Table 1)
  options.output_gain = 1.0f;
  GaussianPolicy policy(116, 60, options, rng);
  RunningNormalizer normalizer(116);
  normalizer.Update(Eigen::MatrixXf::Random(116, 100));
  return PolicyModel(1, std::move(policy), std::move(normalizer));
}

void BM_PolicyModelAct(benchmark::State& state) {
  const PolicyModel model = DeploymentModel();
  PolicyModel::Workspace workspace = model.MakeWorkspace();
  Eigen::VectorXf observation = Eigen::VectorXf::Random(116);
  for (auto _ : state) {
    const Eigen::VectorXf& action = model.Act(observation.data(), workspace);
    benchmark::DoNotOptimize(action.data());
    observation[0] += 1e-6f;  // a new input every call
  }
}
BENCHMARK(BM_PolicyModelAct)->Unit(benchmark::kMicrosecond);

void BM_MeanNetworkForwardOne(benchmark::State& state) {
  const PolicyModel model = DeploymentModel();
  Mlp::Workspace workspace = model.policy().MakeWorkspace();
  Eigen::VectorXf observation = Eigen::VectorXf::Random(116);
  for (auto _ : state) {
    const Eigen::VectorXf& action = model.policy().Act(observation, workspace);
    benchmark::DoNotOptimize(action.data());
  }
}
BENCHMARK(BM_MeanNetworkForwardOne)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace exo

BENCHMARK_MAIN();
