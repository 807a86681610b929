#pragma once
// The one place where `session run` chooses what the session runs against (--backend):
// "sim" (MuJoCo) or "can" (the exoskeleton's CiA 402 drives over CAN, core/hw CanBackend:
// --can-plugin socketcan|virtualcan --can-interface can0 [--hw-config FILE], e.g. against
// exobalance-drive-sim). ChooseBackend parses the options; the session service
// (app/wiring/session_service.h) runs the session on either, stored and reported alike.

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "app/cli/cli_args.h"
#include "app/wiring/session_service.h"
#include "database/records.h"

namespace exo::cli {

/// Code of the kInfo event every session records at t = 0 with its run settings (the session
/// service's, app/wiring/session_service.h).
inline constexpr int32_t kRunSettingsEventCode = app::kRunSettingsEventCode;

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

}  // namespace exo::cli
