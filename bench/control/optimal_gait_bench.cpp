// Latency of the optimal gait controller's tick (BDMG → recognizer → corrector, paper §3-§4)
// with networks of the paper's shapes: BDMG 112-512-512-60 tanh (Table 1), balance
// 39-128-256-64-2, compliance 19-256-512-64-1, corrector 58-256-512-128-4 (ReLU, Tables 4, 5, 7).
// Weights are random (latency does not depend on them); the flagged path is forced with a
// balance threshold above 1.
//
// Figure to reach: the whole flagged tick (BDMG + both predictions + correction) within the
// control period of 20 ms (50 Hz) with a wide margin: <= 1 ms on one core, so that the
// simulation or the drive I/O keeps the rest of the period. PSO (offline, dataset generation)
// is measured for scale: one abnormal sample, Table 6 (100 particles, 200 iterations, no early
// termination).
// Measured 2026-12-13 on this machine (2 cores shared with the BDMG training, load 2.3, Release,
// nice 15; median of 3): flagged tick 81 µs wall / 81 µs CPU, unflagged 64 / 53 µs, recognizer
// (both networks) 16 / 14 µs, corrector forward 19 / 19 µs; PSO per sample 285 / 273 ms.
// Under load 7 (parallel builds): flagged tick 561 µs wall / 122 µs CPU. Either way < 3 % of
// the 20 ms period. Re-run: `build/bench/optimal_gait_bench --benchmark_repetitions=5`.

#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "core/control/observation.h"
#include "core/control/optimal_gait_controller.h"
#include "core/learn/command_correction.h"
#include "core/learn/supervised_training.h"

namespace exo {
namespace {

using Kind = SupervisedModel::Kind;

std::shared_ptr<const SupervisedModel> Model(Kind kind, int inputs, const std::vector<int>& hidden,
                                             int outputs, uint64_t seed, float scale = 1.0f) {
  Mlp net = MakeSupervisedNetwork(inputs, hidden, outputs, seed, 0.1f);
  RunningNormalizer normalizer(inputs);
  normalizer.Update(Eigen::MatrixXf::Random(inputs, 100));
  return std::make_shared<const SupervisedModel>(kind, kRecognizerSpecVersion, std::move(net),
                                                 std::move(normalizer),
                                                 Eigen::VectorXf::Constant(outputs, scale));
}

struct Fixture {
  std::shared_ptr<const ReferenceGait> gait = std::make_shared<const ReferenceGait>(
      ReferenceGait::LoadDeepMimic(std::string(EXO_RESOURCE_DIR) + "/gait/humanoid3d_walk.txt"));
  std::shared_ptr<const SupervisedModel> balance =
      Model(Kind::kBalance, kBalanceFeatureCount, {128, 256, 64}, 2, 1);
  std::shared_ptr<const SupervisedModel> compliance =
      Model(Kind::kCompliance, kComplianceFeatureCount, {256, 512, 64}, 1, 2, 100.0f);
  std::shared_ptr<const SupervisedModel> corrector =
      Model(Kind::kCorrector, kCorrectorFeatureCount, {256, 512, 128}, 4, 3);
  RobotState state;
  GaitState reference;
  std::vector<float> observation = std::vector<float>(kObservationSize);

  Fixture() {
    reference = gait->At(0.3);
    state.q = reference.q;
    state.pelvis_pos = Eigen::Vector3d(1, 0, 0.9);
    state.zmp = Eigen::Vector2d(1.05, 0.0);
    state.force_leg = ForceLeg::kRightThigh;
    state.force_local = Eigen::Vector3d(40, 0, -10);
    BuildObservation(state, reference, 0.3, observation.data());
  }
  std::shared_ptr<BdmgPolicy> Policy() const {
    std::mt19937_64 rng(4);
    GaussianPolicy::Options o;  // 512-512 tanh (Table 1)
    GaussianPolicy p(static_cast<int>(kObservationSize), static_cast<int>(kActionSize), o, rng);
    return std::make_shared<BdmgPolicy>(
        std::make_shared<const PolicyModel>(kObservationSpecVersion, std::move(p),
                                            RunningNormalizer(static_cast<int>(kObservationSize))));
  }
};

void RunTick(benchmark::State& st, double balance_threshold) {
  Fixture f;
  OptimalGaitOptions options;
  options.balance_threshold = balance_threshold;
  OptimalGaitController c(f.Policy(), f.gait, f.balance, f.compliance, f.corrector, options);
  const ControlInput in{f.state, f.reference, 0.3, f.observation.data(), 0.02};
  JointTargets t;
  uint32_t flags = 0;
  for (auto _ : st) {
    f.state.time_s += 0.02;  // a new tick: the BDMG evaluates again
    c.Compute(in, &t, &flags);
    benchmark::DoNotOptimize(t.q.data());
  }
  st.counters["corrected"] = (flags & kControlCorrected) ? 1 : 0;
}

// the whole tick when the recognizer flags the command and the corrector replaces it
void BM_OptimalTickFlagged(benchmark::State& st) { RunTick(st, 1.1); }
BENCHMARK(BM_OptimalTickFlagged)->Unit(benchmark::kMicrosecond);

// the whole tick when the command passes (BDMG + both predictions)
void BM_OptimalTickUnflagged(benchmark::State& st) { RunTick(st, 0.0); }
BENCHMARK(BM_OptimalTickUnflagged)->Unit(benchmark::kMicrosecond);

void BM_RecognizerAssess(benchmark::State& st) {
  Fixture f;
  AbnormalCommandRecognizer r(f.balance, f.compliance);
  RecognizerInput in;
  FillRecognizerInput(f.state, {0.1, 0.2, 0.3, 0.4}, *f.gait, &in);
  for (auto _ : st) {
    in.command[0] += 1e-9;
    const RecognizerVerdict v = r.Assess(in);
    benchmark::DoNotOptimize(v.p_balanced);
  }
}
BENCHMARK(BM_RecognizerAssess)->Unit(benchmark::kMicrosecond);

void BM_CorrectorForward(benchmark::State& st) {
  Fixture f;
  AbnormalCommandCorrector c(f.corrector);
  RecognizerInput in;
  FillRecognizerInput(f.state, {0.1, 0.2, 0.3, 0.4}, *f.gait, &in);
  std::array<double, kExoJointCount> z{};
  for (auto _ : st) {
    in.command[0] += 1e-9;
    benchmark::DoNotOptimize(c.Correct(in, &z));
  }
}
BENCHMARK(BM_CorrectorForward)->Unit(benchmark::kMicrosecond);

// §4.1's offline search for one sample, all 200 iterations (termination disabled)
void BM_PsoCorrectionPerSample(benchmark::State& st) {
  Fixture f;
  CommandObjective objective(*f.balance, *f.compliance);
  RecognizerInput in;
  FillRecognizerInput(f.state, {-0.3, 0.2, 0.5, 0.1}, *f.gait, &in);
  PsoOptions o;
  o.termination_value.reset();
  uint64_t seed = 1;
  for (auto _ : st) {
    const CorrectionOutcome r = OptimizeCommand(objective, in, o, seed++);
    benchmark::DoNotOptimize(r.z.data());
  }
}
BENCHMARK(BM_PsoCorrectionPerSample)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace
}  // namespace exo

BENCHMARK_MAIN();
