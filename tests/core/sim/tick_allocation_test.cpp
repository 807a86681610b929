// DESIGN.md "Threading": a control tick never allocates. A counting global operator new (and
// malloc & co., which Eigen and C code use) proves it for the simulated tick: ReferenceWearer
// and PositionController compute the targets, ExoSimulation steps (PD servos, perturbations,
// interaction force, balance, falls), FillState and BuildObservation feed the next tick; and
// the training tick, ExoEnvironment::Step.
#include <QtTest>

#include <array>
#include <cstdlib>
#include <new>

#include "core/control/controller.h"
#include "core/control/observation.h"
#include "core/sim/exo_environment.h"
#include "core/sim/exo_simulation.h"
#include "core/sim/protocol.h"
#include "tests/core/sim/sim_test_support.h"

// ---- counting allocator (this thread only) ----
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}
namespace {
thread_local long g_allocations = 0;
}
extern "C" {
void* malloc(std::size_t size) {
  ++g_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  ++g_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  ++g_allocations;
  return __libc_realloc(p, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  ++g_allocations;
  *out = __libc_memalign(alignment, size);
  return *out ? 0 : 12;  // ENOMEM
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  ++g_allocations;
  return __libc_memalign(alignment, size);
}
}
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = __libc_malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace exo;

namespace {

// perturbations of every kind during the measured ticks: pushes (timed, at a phase, on a joint
// crossing) and an interaction force
constexpr char kBusyProtocol[] = R"({"name": "busy", "events": [
  {"trigger": {"type": "time", "at_s": 0.3}, "segment": "pelvis", "kind": "push", "magnitude_n": 80,
   "direction": [1, 0, 0], "duration_s": 0.2},
  {"trigger": {"type": "time", "at_s": 0.5}, "segment": "right_thigh", "kind": "interaction", "magnitude_n": 60,
   "direction": [0, 0, -1]},
  {"trigger": {"type": "phase", "cycle": 0, "phase": 0.9}, "segment": ["left_shank", "right_shank"],
   "kind": "push", "magnitude_n": [20, 40], "duration_s": -1},
  {"trigger": {"type": "joint_angle", "joint": "left_knee", "flexion_rad": 0.3}, "segment": "left_thigh",
   "kind": "interaction", "magnitude_n": 30, "direction": [-1, 0, 0]}]})";

}  // namespace

class TickAllocationTest : public QObject {
  Q_OBJECT
 private slots:
  void theCounterCounts() {
    // the test can fail: the counter sees an allocation made here
    const long before = g_allocations;
    auto* p = new std::array<double, 64>;
    delete p;
    void* q = std::malloc(10);
    std::free(q);
    QCOMPARE(g_allocations - before, 2L);
  }

  void sessionTickDoesNotAllocate() {
    ExoSimulation sim(SimConfig{}, test::WalkingGait());
    sim.SetProtocol(Protocol::FromJson(kBusyProtocol), 3);
    sim.Reset(0.8);
    ReferenceWearer wearer;
    PositionController controller;
    RobotState state;
    JointTargets targets;
    std::array<float, kObservationSize> observation{};
    uint32_t flags = 0;
    int ticks = 0, fired = 0, with_force = 0;
    const auto tick = [&] {
      sim.FillState(&state);
      BuildObservation(state, sim.Reference(), sim.Phase(), observation.data());
      const ControlInput in{state, sim.Reference(), sim.Phase(), observation.data(), sim.Config().control_dt};
      wearer.Compute(in, &targets);
      controller.Compute(in, &targets, &flags);
      sim.Step(targets);
      fired += static_cast<int>(sim.FiredCount());
      with_force += sim.Interaction().Active();
      ++ticks;
    };
    for (int i = 0; i < 5; ++i) tick();  // warm-up
    const long before = g_allocations;
    while (sim.Time() < 1.5) tick();  // goes on after a fall too: the tick is the same code
    const long allocations = g_allocations - before;
    qInfo("%d ticks, %d perturbations fired, %d ticks with an interaction force, fallen %d", ticks, fired,
          with_force, sim.Fallen());
    QCOMPARE(allocations, 0L);
    QVERIFY(fired >= 3);  // the perturbation paths were exercised
    QVERIFY(with_force > 0);
  }

  void environmentStepDoesNotAllocate() {
    ExoEnvironmentConfig c;
    c.stage = Stage(4);  // random interaction forces too
    ExoEnvironment env(c, test::WalkingGait());
    std::array<float, kObservationSize> obs{};
    std::array<float, kActionSize> action{};
    env.Reset(5, obs.data());
    for (int i = 0; i < 5; ++i) env.Step(action.data(), obs.data());
    const long before = g_allocations;
    int resets = 0;
    for (int i = 0; i < 300; ++i) {
      action[i % kActionSize] = 0.01f * static_cast<float>(i % 7);
      const StepResult r = env.Step(action.data(), obs.data());
      if (r.terminated || r.truncated) {
        env.Reset(100 + i, obs.data());  // episodes restart in the rollout loop as well
        ++resets;
      }
    }
    QCOMPARE(g_allocations - before, 0L);
    QVERIFY(resets > 0);
  }
};

QTEST_APPLESS_MAIN(TickAllocationTest)
#include "tick_allocation_test.moc"
