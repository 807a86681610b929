#pragma once
// Runs one session: Backend -> Controller -> Backend, tick by tick, streaming Samples
// (DESIGN.md "A session, as data" and "Threading").

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "core/control/backend.h"
#include "core/control/controller.h"
#include "core/control/observation.h"
#include "core/control/safety_supervisor.h"
#include "core/metrics/metrics_accumulator.h"
#include "core/session/sample_sink.h"

namespace exo {

/// How long and how a session runs.
struct SessionConfig {
  double duration_s = 10;     ///< stop after this session time, s (0: no time limit)
  int gait_cycles = 0;        ///< stop after this many reference gait cycles (0: none)
  double start_phase = 0;     ///< reference phase at t = 0 (must match the backend's reset)
  bool realtime = false;      ///< tick on wall-clock deadlines; else as fast as possible
  bool stop_on_fall = true;   ///< end the session when the backend reports a fall
  std::size_t recent_samples = 1024;  ///< ring of recent samples for the UI
  SafetyLimits safety;        ///< the supervisor's limits (force threshold: session params)

  /// Throws std::invalid_argument naming the field if out of range.
  void Validate() const;
};

/// Commands from other threads, applied at the start of the next tick.
enum class SessionCommand { kPause, kResume, kStop, kEmergencyStop };

/// How a session ended.
enum class SessionOutcome { kRunning, kCompleted, kStopped, kEmergencyStopped, kFallen, kFault };
/// Stable name ("completed", "emergency_stopped", ...).
const char* SessionOutcomeName(SessionOutcome o);

/// The latest state for the UI / CLI progress, copied under a short lock.
struct SessionSnapshot {
  Sample sample;
  std::array<double, 3> pelvis{};
  uint64_t ticks = 0;
  uint64_t overruns = 0;       ///< realtime ticks that missed their deadline
  uint64_t sink_overflows = 0; ///< samples/events a sink could not queue
  bool paused = false;
  SessionOutcome outcome = SessionOutcome::kRunning;
};

/// Runs the loop on the calling thread (Run) or on its own std::thread (Start/Join). Post and
/// the snapshot accessors are thread-safe; everything else belongs to the owner's thread.
class SessionRunner {
 public:
  /// The parts outlive the runner. `sinks` and `metrics` may be empty / null. Allocates every
  /// buffer here; the loop itself does not allocate.
  SessionRunner(SessionConfig config, Backend& backend, WearerModel& wearer, Controller& controller,
                std::shared_ptr<const ReferenceGait> gait, std::vector<SampleSink*> sinks,
                MetricsAccumulator* metrics);
  ~SessionRunner();
  SessionRunner(const SessionRunner&) = delete;
  SessionRunner& operator=(const SessionRunner&) = delete;

  /// Runs to the end on this thread.
  SessionOutcome Run();
  /// Runs on a new thread; Join waits for the outcome.
  void Start();
  SessionOutcome Join();
  /// Any thread.
  void Post(SessionCommand command);
  /// Any thread.
  SessionSnapshot Snapshot() const;
  /// Any thread: copies up to `max` most recent samples, oldest first; returns the count.
  std::size_t RecentSamples(Sample* out, std::size_t max) const;

 private:
  bool Tick();  // false when the session ends
  void DrainCommands();
  void Emit(const SessionEvent& e);
  void Publish(const Sample& s);

  SessionConfig config_;
  Backend& backend_;
  WearerModel& wearer_;
  Controller& controller_;
  std::shared_ptr<const ReferenceGait> gait_;
  std::vector<SampleSink*> sinks_;
  MetricsAccumulator* metrics_;

  // control-thread state
  RobotState state_;
  GaitState reference_;
  std::vector<float> observation_;
  JointTargets targets_;
  std::array<SessionEvent, 16> events_;
  SafetySupervisor safety_;
  JointTargets pause_targets_;  // the posture held while paused
  double dt_;
  uint64_t ticks_ = 0, overruns_ = 0, overflows_ = 0;
  bool last_tick_overran_ = false;
  bool paused_ = false;
  SessionOutcome outcome_ = SessionOutcome::kRunning;

  // cross-thread
  mutable std::mutex commands_mutex_;
  std::vector<SessionCommand> commands_;  // reserved; bounded
  std::atomic<bool> has_commands_{false};
  mutable std::mutex snapshot_mutex_;
  SessionSnapshot snapshot_;
  std::vector<Sample> recent_;
  std::size_t recent_next_ = 0, recent_count_ = 0;
  std::thread thread_;
};

}  // namespace exo
