// Simulation throughput of the shipped human-exoskeleton model (resources/model/exo_human.xml).
// Figure to reach: ExoSimulation::Step adds <= 10 % to the raw physics per physics step (its
// PD servos, drive limits, external forces, perturbation scheduler, reference lookup, balance
// estimate and fall check around control_dt / timestep = 4 mj_step calls). DESIGN.md measured
// ~15 k physics steps/s for a 30-DoF humanoid on one core with MuJoCo 2.2.2.
//
//   BM_RawMjStep          mj_step alone, standing, the drives' last torques held (physics steps/s)
//   BM_ExoSimulationStep  ExoSimulation::Step, standing under PD (physics steps/s)
//   BM_StepOverhead       both interleaved in one loop, timed in thread CPU time, so that a loaded
//                         machine (training runs here) affects both alike; reports
//                         overhead_pct = (sim time / raw time per physics step) - 1
//   BM_ExoEnvironmentStep ExoEnvironment::Step with a zero action (walking from random phases,
//                         reset on a fall as rollouts do), control steps/s
//
// Standing, not walking, for the comparison: under position control the walking model falls
// within a second and a falling body's contacts change the cost from step to step.
#include <benchmark/benchmark.h>

#include <ctime>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/sim/exo_environment.h"
#include "core/sim/exo_simulation.h"
#include "core/sim/mujoco_handles.h"

namespace {

// CPU time of this thread: the machine is shared (training runs here), wall time is not ours
double ThreadSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

constexpr std::size_t kRightHipY = 17, kRightAnkleY = 21, kLeftHipY = 24, kLeftAnkleY = 28;
constexpr double kLean = 0.05;  // quiet stance: legs inclined 0.05 rad, CoM over the feet

std::shared_ptr<const exo::ReferenceGait> StandingGait() {
  std::vector<exo::GaitFrame> frames(5);
  for (exo::GaitFrame& f : frames) {
    f.root_pos = Eigen::Vector3d(0, 0, (0.421546 + 0.40987) * std::cos(kLean) + 0.05);
    f.q[kRightHipY] = f.q[kLeftHipY] = kLean;
    f.q[kRightAnkleY] = f.q[kLeftAnkleY] = -kLean;
  }
  return std::make_shared<const exo::ReferenceGait>(std::move(frames), 1.0);
}

exo::JointTargets StandingTargets() {
  exo::JointTargets t;
  t.q[kRightHipY] = t.q[kLeftHipY] = kLean;
  t.q[kRightAnkleY] = t.q[kLeftAnkleY] = -kLean;
  return t;
}

// the raw physics in the state ExoSimulation reaches after 1 s of standing: same pose, same
// contacts, the drives' torques of that instant held constant; restored every `period` steps
struct RawPhysics {
  exo::MjModelPtr m = exo::LoadModel(exo::DefaultModelPath());
  exo::MjDataPtr d = exo::MakeData(m.get());
  std::vector<mjtNum> qpos, qvel, ctrl, warm;
  int steps = 0;
  static constexpr int kPeriod = 200;

  explicit RawPhysics(const exo::ExoSimulation& settled) {
    const mjData* s = settled.Data();
    qpos.assign(s->qpos, s->qpos + m->nq);
    qvel.assign(s->qvel, s->qvel + m->nv);
    ctrl.assign(s->ctrl, s->ctrl + m->nu);
    warm.assign(s->qacc_warmstart, s->qacc_warmstart + m->nv);
    Restore();
  }
  void Restore() {
    std::copy(qpos.begin(), qpos.end(), d->qpos);
    std::copy(qvel.begin(), qvel.end(), d->qvel);
    std::copy(ctrl.begin(), ctrl.end(), d->ctrl);
    std::copy(warm.begin(), warm.end(), d->qacc_warmstart);
    steps = 0;
  }
  void Step() {
    mj_step(m.get(), d.get());
    if (++steps == kPeriod) Restore();
  }
};

std::unique_ptr<exo::ExoSimulation> StandingSimulation() {
  auto sim = std::make_unique<exo::ExoSimulation>(exo::SimConfig{}, StandingGait());
  const exo::JointTargets t = StandingTargets();
  for (int i = 0; i < 50; ++i) sim->Step(t);
  return sim;
}

int Substeps(const exo::ExoSimulation& sim) {
  return static_cast<int>(std::lround(sim.Config().control_dt / sim.Model()->opt.timestep));
}

void BM_RawMjStep(benchmark::State& state) {
  const auto sim = StandingSimulation();
  RawPhysics raw(*sim);
  for (auto _ : state) raw.Step();
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("physics steps");
}
BENCHMARK(BM_RawMjStep)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

void BM_ExoSimulationStep(benchmark::State& state) {
  auto sim = StandingSimulation();
  const exo::JointTargets t = StandingTargets();
  const int substeps = Substeps(*sim);
  long ticks = 0;
  for (auto _ : state) {
    sim->Step(t);
    if (++ticks % 500 == 0) {  // 10 s of standing, then start again
      state.PauseTiming();
      sim->Reset(0);
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations() * substeps);
  state.SetLabel("physics steps (" + std::to_string(substeps) + " per control step)");
}
BENCHMARK(BM_ExoSimulationStep)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

void BM_StepOverhead(benchmark::State& state) {
  auto sim = StandingSimulation();
  RawPhysics raw(*sim);
  const exo::JointTargets t = StandingTargets();
  const int substeps = Substeps(*sim);
  constexpr int kTicks = 50;
  double raw_s = 0, sim_s = 0;
  long raw_steps = 0, sim_steps = 0, chunks = 0;
  for (auto _ : state) {
    const double t0 = ThreadSeconds();
    for (int i = 0; i < kTicks; ++i) sim->Step(t);
    const double t1 = ThreadSeconds();
    for (int i = 0; i < kTicks * substeps; ++i) raw.Step();
    const double t2 = ThreadSeconds();
    sim_s += t1 - t0;
    raw_s += t2 - t1;
    sim_steps += kTicks * substeps;
    raw_steps += kTicks * substeps;
    if (++chunks % 10 == 0) {
      state.PauseTiming();
      sim->Reset(0);
      state.ResumeTiming();
    }
  }
  const double raw_rate = raw_steps / raw_s, sim_rate = sim_steps / sim_s;
  state.counters["raw_steps_per_s"] = raw_rate;
  state.counters["sim_steps_per_s"] = sim_rate;
  state.counters["overhead_pct"] = 100.0 * (raw_rate / sim_rate - 1.0);
}
BENCHMARK(BM_StepOverhead)->Unit(benchmark::kMillisecond)->MinTime(5.0);

void BM_ExoEnvironmentStep(benchmark::State& state) {
  exo::ExoEnvironmentConfig c;
  c.stage = exo::Stage(static_cast<int>(state.range(0)));
  auto gait = std::make_shared<const exo::ReferenceGait>(exo::ReferenceGait::LoadDeepMimic(exo::DefaultGaitPath()));
  exo::ExoEnvironment env(c, gait);
  std::vector<float> obs(env.ObservationSize()), action(env.ActionSize(), 0.0f);
  uint64_t seed = 1;
  long episodes = 1;
  env.Reset(seed, obs.data());
  for (auto _ : state) {
    const exo::StepResult r = env.Step(action.data(), obs.data());
    if (r.terminated || r.truncated) {
      env.Reset(++seed, obs.data());
      ++episodes;
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["steps_per_episode"] = static_cast<double>(state.iterations()) / episodes;
  state.SetLabel("control steps, stage " + std::to_string(state.range(0)));
}
BENCHMARK(BM_ExoEnvironmentStep)->Arg(1)->Arg(4)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
