// SessionRunner's own contract, against a real SimBackend on the shipped MJCF: a session ends
// at its duration or its gait cycles with one sample a tick in every sink; commands posted from
// any thread are applied at the start of the next tick (pause holds the posture of the tick
// before, resume follows the reference again, stop ends, an emergency stop also holds the
// backend and wins over a stop); a fall ends the session only when asked; a sink that refuses
// is counted; a configuration out of range is refused. Ticks are counted, never timed.

#include <QtTest>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include "core/control/controller.h"
#include "core/metrics/metrics_accumulator.h"
#include "core/session/session_runner.h"
#include "core/sim/exo_simulation.h"
#include "core/sim/sim_backend.h"
#include "tests/core/sim/sim_test_support.h"

namespace exo {
namespace {

constexpr double kDt = 0.02;  // SimConfig's control period

// keeps up to `capacity` samples and events (storage reserved up front: Push never allocates)
// and refuses the rest, as a full recorder queue does
class RecordingSink final : public SampleSink {
 public:
  explicit RecordingSink(std::size_t capacity = 4096) : capacity_(capacity) {
    samples.reserve(capacity);
    events.reserve(capacity);
  }
  bool PushSample(const Sample& s) noexcept override {
    if (samples.size() == capacity_) return false;
    samples.push_back(s);
    if (on_sample) on_sample(samples.size() - 1);
    return true;
  }
  bool PushEvent(const SessionEvent& e) noexcept override {
    if (events.size() == capacity_) return false;
    events.push_back(e);
    return true;
  }
  std::vector<EventType> EventTypes() const {
    std::vector<EventType> out;
    for (const SessionEvent& e : events) out.push_back(e.type);
    return out;
  }
  /// "t type message" of every event, for a failure's message
  QString Described() const {
    QString out;
    for (const SessionEvent& e : events) {
      out += QString("%1 s %2 %3; ").arg(e.time_s).arg(EventTypeName(e.type).data()).arg(e.Message().data());
    }
    return out;
  }
  std::function<void(std::size_t)> on_sample;  ///< called on the control thread, sample index
  std::vector<Sample> samples;
  std::vector<SessionEvent> events;

 private:
  std::size_t capacity_;
};

// the real SimBackend, with the Hold() calls counted (what the runner asks of its backend on
// an emergency stop)
class HoldCountingBackend final : public Backend {
 public:
  explicit HoldCountingBackend(SimBackend& inner) : inner_(inner) {}
  std::string_view Name() const override { return inner_.Name(); }
  double ControlPeriod() const override { return inner_.ControlPeriod(); }
  bool SimulatesTime() const override { return inner_.SimulatesTime(); }
  BackendStatus Read(RobotState* state) noexcept override { return inner_.Read(state); }
  BackendStatus Apply(const JointTargets& targets) noexcept override { return inner_.Apply(targets); }
  void Hold() noexcept override {
    ++holds;
    inner_.Hold();
  }
  std::size_t TakeEvents(SessionEvent* out, std::size_t max) noexcept override {
    return inner_.TakeEvents(out, max);
  }
  int holds = 0;

 private:
  SimBackend& inner_;
};

struct Rig {
  explicit Rig(std::shared_ptr<const ReferenceGait> g = test::WalkingGait(), double support = 0.3)
      : gait(std::move(g)) {
    SimConfig c;
    c.body_weight_support = support;
    sim = std::make_unique<SimBackend>(std::make_unique<ExoSimulation>(c, gait), 0.0);
    backend = std::make_unique<HoldCountingBackend>(*sim);
  }
  std::shared_ptr<const ReferenceGait> gait;
  std::unique_ptr<SimBackend> sim;
  std::unique_ptr<HoldCountingBackend> backend;
  ReferenceWearer wearer;
  PositionController controller;
};

SessionConfig Seconds(double duration_s) {
  SessionConfig c;
  c.duration_s = duration_s;
  return c;
}

// a long session on its own thread that a fall does not end: only a command can, long before
// its 600 s
struct Running {
  Running() {
    SessionConfig c = Seconds(600);
    c.stop_on_fall = false;
    runner.emplace(c, *rig.backend, rig.wearer, rig.controller, rig.gait,
                   std::vector<SampleSink*>{&sink}, nullptr);
  }
  /// Starts the loop; true once it has ticked a few times (60 s: only the limit of a hang).
  bool Start() {
    runner->Start();
    return QTest::qWaitFor([this] { return runner->Snapshot().ticks >= 3; }, 60000);
  }
  Rig rig;
  RecordingSink sink{1 << 16};
  std::optional<SessionRunner> runner;
};

}  // namespace

class SessionRunnerTest : public QObject {
  Q_OBJECT

 private slots:
  void endsAtItsDurationWithOneSampleATickInEverySink() {
    Rig rig;
    RecordingSink a, b;
    MetricsAccumulator metrics(MetricsAccumulator::CapacityFor(1.0, 1 / kDt));
    SessionConfig config = Seconds(1.0);
    config.recent_samples = 8;
    SessionRunner runner(config, *rig.backend, rig.wearer, rig.controller, rig.gait, {&a, &b},
                         &metrics);
    QCOMPARE(runner.Run(), SessionOutcome::kCompleted);
    QCOMPARE(a.samples.size(), std::size_t{50});  // t = 0, 0.02, ..., 0.98
    QCOMPARE(b.samples.size(), a.samples.size());
    QCOMPARE(metrics.size(), a.samples.size());
    for (std::size_t i = 0; i < a.samples.size(); ++i) {
      QCOMPARE(a.samples[i].time_s, b.samples[i].time_s);
      QVERIFY(std::abs(a.samples[i].time_s - static_cast<double>(i) * kDt) < 1e-9);
      QCOMPARE(a.samples[i].q, b.samples[i].q);
    }
    QVERIFY2(a.events.empty(), "nothing happened in a plain session");
    const SessionSnapshot snap = runner.Snapshot();
    QCOMPARE(snap.outcome, SessionOutcome::kCompleted);
    QCOMPARE(snap.ticks, uint64_t{50});
    QCOMPARE(snap.overruns, uint64_t{0});  // not realtime: no deadlines
    QCOMPARE(snap.sink_overflows, uint64_t{0});
    QCOMPARE(snap.sample.time_s, a.samples.back().time_s);
    // the ring holds the last 8 samples, oldest first
    std::vector<Sample> recent(20);
    QCOMPARE(runner.RecentSamples(recent.data(), recent.size()), std::size_t{8});
    for (std::size_t i = 0; i < 8; ++i) QCOMPARE(recent[i].time_s, a.samples[42 + i].time_s);
    QCOMPARE(rig.backend->holds, 0);
  }

  void endsAfterItsGaitCycles() {
    Rig rig;
    RecordingSink sink;
    SessionConfig config;
    config.duration_s = 0;
    config.gait_cycles = 1;
    config.stop_on_fall = false;  // position control's wearer may fall within the cycle
    SessionRunner runner(config, *rig.backend, rig.wearer, rig.controller, rig.gait, {&sink}, nullptr);
    QVERIFY2(runner.Run() == SessionOutcome::kCompleted, qPrintable(sink.Described()));
    // the last tick is the one after which one cycle of the reference has passed
    const double cycle = rig.gait->CycleDuration();
    const std::size_t n = sink.samples.size();
    QVERIFY(n > 1);
    QVERIFY2(static_cast<double>(n) * kDt >= cycle - 1e-9, qPrintable(QString::number(n)));
    QVERIFY2(static_cast<double>(n - 1) * kDt < cycle - 1e-9, qPrintable(QString::number(n)));
  }

  void commandsApplyAtTheStartOfTheNextTick() {
    Rig rig;
    RecordingSink sink;
    SessionRunner* runner = nullptr;
    // posted on the control thread from inside the sink, right after sample i
    sink.on_sample = [&runner](std::size_t i) {
      if (i == 9) runner->Post(SessionCommand::kPause);
      if (i == 19) runner->Post(SessionCommand::kResume);
      if (i == 29) runner->Post(SessionCommand::kStop);
    };
    SessionRunner r(Seconds(10), *rig.backend, rig.wearer, rig.controller, rig.gait, {&sink}, nullptr);
    runner = &r;
    QCOMPARE(r.Run(), SessionOutcome::kStopped);
    QCOMPARE(sink.samples.size(), std::size_t{30});  // the stop ends the loop before tick 30
    // on resume the command steps back to the reference: the safety supervisor limits its rate
    QVERIFY2(sink.EventTypes() == (std::vector<EventType>{EventType::kPause, EventType::kResume,
                                                           EventType::kSafetyReaction,
                                                           EventType::kStop}),
             qPrintable(sink.Described()));
    // paused from tick 10: the exo holds the joints where tick 9 measured them
    for (std::size_t i = 10; i < 20; ++i) {
      QCOMPARE(sink.samples[i].command, sink.samples[9].q);
    }
    // before the pause the command is the reference's (position control); after it, it leaves
    // the held posture again
    QCOMPARE(sink.samples[5].command, sink.samples[5].q_ref);
    QVERIFY(sink.samples[20].command != sink.samples[9].q);
    QCOMPARE(sink.events[0].time_s, sink.samples[9].time_s);
    QCOMPARE(sink.events[1].time_s, sink.samples[19].time_s);
    QCOMPARE(sink.events[3].time_s, sink.samples[29].time_s);
    QCOMPARE(rig.backend->holds, 0);  // an operator stop does not hold the drives
    QCOMPARE(r.Snapshot().outcome, SessionOutcome::kStopped);
  }

  void emergencyStopHoldsTheBackendAndWinsOverAStop() {
    Rig rig;
    RecordingSink sink;
    SessionRunner* runner = nullptr;
    sink.on_sample = [&runner](std::size_t i) {
      if (i == 4) {
        runner->Post(SessionCommand::kStop);
        runner->Post(SessionCommand::kEmergencyStop);
      }
    };
    SessionRunner r(Seconds(10), *rig.backend, rig.wearer, rig.controller, rig.gait, {&sink}, nullptr);
    runner = &r;
    QCOMPARE(r.Run(), SessionOutcome::kEmergencyStopped);
    QCOMPARE(sink.samples.size(), std::size_t{5});
    QCOMPARE(sink.EventTypes(), (std::vector<EventType>{EventType::kStop, EventType::kEmergencyStop}));
    QCOMPARE(rig.backend->holds, 1);
  }

  void emergencyStopFromAnotherThreadEndsARunningSession() {
    Running session;
    QVERIFY(session.Start());
    QVERIFY_THROWS_EXCEPTION(std::logic_error, session.runner->Start());
    session.runner->Post(SessionCommand::kEmergencyStop);
    QCOMPARE(session.runner->Join(), SessionOutcome::kEmergencyStopped);
    const SessionSnapshot snap = session.runner->Snapshot();
    QCOMPARE(snap.ticks, uint64_t(session.sink.samples.size()));
    QVERIFY(snap.ticks < 30000);  // ended long before its 600 s
    QCOMPARE(session.sink.events.back().type, EventType::kEmergencyStop);
    QCOMPARE(session.rig.backend->holds, 1);
  }

  void destroyingARunningSessionStopsIt() {
    Running session;
    QVERIFY(session.Start());
    session.runner.reset();  // joins the loop
    QVERIFY(!session.sink.events.empty());
    QCOMPARE(session.sink.events.back().type, EventType::kStop);
    QVERIFY(session.sink.samples.size() < 30000);
    QCOMPARE(session.rig.backend->holds, 0);
  }

  // a model leaning far forward over its ankles (within the hips' range) with no harness
  // topples: the pelvis goes below SimConfig::fall_height_m
  void fallEndsTheSessionOnlyWhenAsked() {
    const auto leaning = test::StandingGait(0.5);
    RecordingSink stopped;
    {
      Rig rig(leaning, 0.0);
      SessionRunner runner(Seconds(5), *rig.backend, rig.wearer, rig.controller, rig.gait,
                           {&stopped}, nullptr);
      QCOMPARE(runner.Run(), SessionOutcome::kFallen);
    }
    QVERIFY(stopped.samples.size() < 250);
    QVERIFY(stopped.samples.back().flags & kSampleFallen);
    for (std::size_t i = 0; i + 1 < stopped.samples.size(); ++i) {
      QVERIFY2(!(stopped.samples[i].flags & kSampleFallen), "the first fallen tick ends it");
    }
    QVERIFY2(stopped.EventTypes() == std::vector<EventType>{EventType::kFall},
             qPrintable(stopped.Described()));
    QCOMPARE(stopped.events.back().time_s, stopped.samples.back().time_s);

    RecordingSink kept;
    {
      Rig rig(leaning, 0.0);
      SessionConfig config = Seconds(5);
      config.stop_on_fall = false;
      SessionRunner runner(config, *rig.backend, rig.wearer, rig.controller, rig.gait, {&kept},
                           nullptr);
      QCOMPARE(runner.Run(), SessionOutcome::kCompleted);
    }
    QCOMPARE(kept.samples.size(), std::size_t{250});
    // the same simulation up to the fall, which is flagged but does not end the session
    const std::size_t fell = stopped.samples.size() - 1;
    QCOMPARE(kept.samples[fell].q, stopped.samples[fell].q);
    QVERIFY(kept.samples[fell].flags & kSampleFallen);
    QVERIFY(kept.samples.back().flags & kSampleFallen);
    QVERIFY(kept.events.empty());
  }

  void refusedSamplesAndEventsAreCounted() {
    Rig rig;
    RecordingSink full(5);
    RecordingSink roomy;
    SessionRunner* runner = nullptr;
    roomy.on_sample = [&runner](std::size_t i) {
      if (i == 19) runner->Post(SessionCommand::kStop);
    };
    SessionRunner r(Seconds(10), *rig.backend, rig.wearer, rig.controller, rig.gait,
                    {&full, &roomy}, nullptr);
    runner = &r;
    QCOMPARE(r.Run(), SessionOutcome::kStopped);
    QCOMPARE(roomy.samples.size(), std::size_t{20});
    QCOMPARE(full.samples.size(), std::size_t{5});
    QCOMPARE(full.events.size(), std::size_t{1});  // the stop: room for it was left
    QCOMPARE(r.Snapshot().sink_overflows, uint64_t{15});
  }

  void configurationOutOfRangeIsRefused() {
    Rig rig;
    auto make = [&rig](SessionConfig c) {
      SessionRunner r(c, *rig.backend, rig.wearer, rig.controller, rig.gait, {}, nullptr);
    };
    SessionConfig no_end;
    no_end.duration_s = 0;
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, make(no_end));
    SessionConfig phase;
    phase.start_phase = 1.0;
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, make(phase));
    SessionConfig cycles;
    cycles.gait_cycles = -1;
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, make(cycles));
    try {
      make(Seconds(-1));
      QFAIL("a negative duration was accepted");
    } catch (const std::invalid_argument& e) {
      QVERIFY2(QString(e.what()).contains("session duration"), e.what());
    }
  }
};

}  // namespace exo

QTEST_GUILESS_MAIN(exo::SessionRunnerTest)
#include "session_runner_test.moc"
