#include "app/cli/session_backend.h"

#include "core/hw/can_backend.h"
#include "core/install/data_dirs.h"
#include "core/sim/exo_simulation.h"

namespace exo::cli {
namespace {

std::string DefaultHwConfigPath() { return exo::ResourceDir() + "/hw/exo_drives.json"; }

}  // namespace

BackendChoice ChooseBackend(const Args& args) {
  BackendChoice b;
  b.name = args.String("backend", "sim");
  const bool can_options =
      args.Has("can-plugin") || args.Has("can-interface") || args.Has("hw-config");
  if (b.name == "sim") {
    if (can_options) {
      throw UsageError("--can-plugin, --can-interface and --hw-config need --backend can");
    }
    b.mode = SessionMode::kSimulation;
    return b;
  }
  if (b.name == "can") {
    b.mode = SessionMode::kHardware;
    b.hw_config = args.String("hw-config", DefaultHwConfigPath());
    try {
      const hw::HwConfig config = hw::LoadHwConfig(b.hw_config);
      b.can_plugin = args.String("can-plugin", config.bus.plugin);
      b.can_interface = args.String("can-interface", config.bus.interface);
      hw::CanBackendOptions o;
      o.control_period_s = SimConfig{}.control_dt;
      hw::CanBackend check(config, o);  // the control period fits the SYNC period
    } catch (const std::exception& e) {
      throw UsageError(std::string("--hw-config: ") + e.what());
    }
    if (b.can_plugin.empty() || b.can_interface.empty()) {
      throw UsageError("--can-plugin and --can-interface must not be empty");
    }
    return b;
  }
  throw UsageError("--backend '" + b.name + "' is not available; known: sim, can");
}

}  // namespace exo::cli
