#pragma once
// The one place where `session run` chooses what the session runs against (--backend):
// "sim" (MuJoCo, app/wiring/simulated_session) or "can" (the exoskeleton's CiA 402 drives over
// CAN, core/hw CanBackend: --can-plugin socketcan|virtualcan --can-interface can0
// [--hw-config FILE], e.g. against exobalance-drive-sim). ChooseBackend parses the options,
// RunOnBackend runs the session; both backends are stored and reported alike.

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "app/cli/cli_args.h"
#include "app/wiring/controllers.h"
#include "core/gait/reference_gait.h"
#include "core/metrics/session_metrics.h"
#include "core/session/sample_sink.h"
#include "core/session/session_runner.h"
#include "core/sim/exo_simulation.h"
#include "core/sim/protocol.h"
#include "database/records.h"

namespace exo::cli {

/// Code of the kInfo event `session run` records at t = 0 with the run's settings that the
/// session parameters do not hold; its value is the start phase of the reference in [0, 1).
inline constexpr int32_t kRunSettingsEventCode = 0x5E55;

/// Options of the backends, to add to a subcommand's known options (`session run`).
inline const std::set<std::string>& BackendOptionNames() {
  static const std::set<std::string> names = {"backend", "can-plugin", "can-interface",
                                              "hw-config"};
  return names;
}

/// A backend chosen from the command line.
struct BackendChoice {
  std::string name = "sim";                   ///< --backend value
  SessionMode mode = SessionMode::kSimulation;  ///< what the session record says
  // --backend can
  std::string hw_config;      ///< exobalance-hw/1 file (default resources/hw/exo_drives.json)
  std::string can_plugin;     ///< QCanBus plugin (default: the file's bus.plugin)
  std::string can_interface;  ///< interface (default: the file's bus.interface)
};

/// Parses --backend (default "sim") and, for "can", --can-plugin, --can-interface and
/// --hw-config (the file is loaded and validated here, before anything is written).
/// UsageError naming the value when unknown, unavailable or invalid.
BackendChoice ChooseBackend(const Args& args);

/// What to run.
struct RunRequest {
  std::string controller;
  std::optional<std::string> model_path;
  app::WearerChoice wearer = app::WearerChoice::kAuto;
  std::optional<Protocol> protocol;
  SessionConfig session;
  double friction = SimConfig{}.friction;
  double body_weight_support = 0;  ///< share of m g, [0, 0.5]
  uint64_t seed = 1;
};

/// How it went.
struct RunResult {
  SessionOutcome outcome = SessionOutcome::kRunning;
  SessionMetrics metrics;
  double seconds = 0;       ///< session time reached, s
  double wall_seconds = 0;  ///< wall-clock time of the run, s
};

/// Runs `request` on `backend` on this thread, streaming into `sinks`. Throws what the parts
/// throw (std::invalid_argument for settings out of range).
RunResult RunOnBackend(const BackendChoice& backend, const RunRequest& request,
                       std::shared_ptr<const ReferenceGait> gait, std::vector<SampleSink*> sinks);

}  // namespace exo::cli
