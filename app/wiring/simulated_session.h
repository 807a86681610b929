#pragma once
// A session in MuJoCo from start to end, as the CLI's simulate and evaluate commands and the
// GUI's batch trials run it.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/wiring/controllers.h"
#include "core/metrics/session_metrics.h"
#include "core/session/sample_sink.h"
#include "core/session/session_runner.h"
#include "core/sim/exo_simulation.h"
#include "core/sim/protocol.h"

namespace exo::app {

/// Everything a simulated session needs.
struct SimulatedSessionOptions {
  std::string controller = "position";
  std::optional<std::string> model_path;
  WearerChoice wearer = WearerChoice::kAuto;
  std::optional<Protocol> protocol;
  SimConfig sim;
  SessionConfig session;
  uint64_t seed = 1;                    ///< protocol draws
  std::optional<std::string> frames_dir;  ///< write PNG frames here
  int frame_every = 5;                  ///< one frame every N control ticks
  std::vector<SampleSink*> sinks;       ///< e.g. the database recorder
  MetricsOptions metrics;
  bool keep_samples = false;            ///< return every sample (evaluation, reports)
  bool yield_on_overload = false;       ///< OptimalGaitOptions::yield_on_overload ("optimal")
  TrajectoryChoice trajectory = TrajectoryChoice::kLearned;  ///< position/admittance control's
};

/// Result of one session.
struct SimulatedSessionResult {
  SessionOutcome outcome = SessionOutcome::kRunning;
  SessionMetrics metrics;
  double seconds_simulated = 0;
  double wall_seconds = 0;
  bool fell = false;
  int touchdowns = 0;
  std::vector<Sample> samples;          ///< when keep_samples
  std::vector<std::string> frames;      ///< PNG paths written
};

/// Runs the session in batch mode on this thread. Throws what the parts throw on bad input.
SimulatedSessionResult RunSimulatedSession(const SimulatedSessionOptions& options,
                                           std::shared_ptr<const ReferenceGait> gait);

}  // namespace exo::app
