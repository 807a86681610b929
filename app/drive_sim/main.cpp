// exobalance-drive-sim: the exoskeleton's four CiA 402 drives and its sensor nodes on a CAN bus,
// backed by the MuJoCo model (hardware-in-the-loop; app/drive_sim/hil_simulation.h).
//
//   exobalance-drive-sim [--can-plugin virtualcan] [--can-interface can0] [--config FILE]
//       [--fault heartbeat-loss|emcy|bus-off|stuck-joint [--fault-joint NAME] --fault-at S]
//       [--protocol FILE] [--seed N] [--seconds S] [--phase P] [--sim-dt S]
//       [--wearer auto|reference|bdmg] [--model FILE] [--status-every S]
//
// Start it before the master (exobalance-cli session run --backend can ...): over virtualcan
// the first process on a port hosts the bus. It prints one line per event on stdout and
// "ready: ..." once the nodes are on the bus. SIGINT/SIGTERM end it.

#include <QCoreApplication>
#include <QLoggingCategory>
#include <QTimer>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>

#include "app/drive_sim/hil_simulation.h"
#include "core/hw/can_bus.h"
#include "core/install/data_dirs.h"
#include "core/sim/mujoco_handles.h"

namespace {

std::atomic<bool> g_quit{false};

void OnSignal(int) { g_quit = true; }

const char* kUsage =
    "usage: exobalance-drive-sim [--can-plugin virtualcan] [--can-interface can0] [--config FILE]\n"
    "         [--fault heartbeat-loss|emcy|bus-off|stuck-joint [--fault-joint right_knee]\n"
    "          --fault-at SECONDS (after the drives were enabled)] [--protocol FILE] [--seed N]\n"
    "         [--seconds S] [--phase P] [--sim-dt S] [--wearer auto|reference|bdmg]\n"
    "         [--model FILE] [--status-every S]\n";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double Number(const std::map<std::string, std::string>& a, const std::string& key, double fallback,
              double lo, double hi) {
  auto it = a.find(key);
  if (it == a.end()) {
    return fallback;
  }
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || *end != '\0' || !(v >= lo && v <= hi)) {
    throw UsageError("--" + key + " '" + it->second + "': expected a number in [" +
                     std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v;
}

exo::app::HilOptions Parse(int argc, char** argv) {
  static const char* kKnown[] = {
      "can-plugin", "can-interface", "config", "fault",  "fault-joint", "fault-at", "protocol",
      "seed",       "seconds",       "phase",  "sim-dt", "wearer",      "model",    "status-every"};
  std::map<std::string, std::string> a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      std::exit(0);
    }
    bool known = false;
    for (const char* k : kKnown) {
      known |= arg == std::string("--") + k;
    }
    if (!known) {
      throw UsageError("unknown option '" + arg + "'");
    }
    if (i + 1 >= argc) {
      throw UsageError("option '" + arg + "' needs a value");
    }
    a[arg.substr(2)] = argv[++i];
  }
  exo::app::HilOptions o;
  o.config_path =
      a.count("config") ? a["config"] : exo::ResourceDir() + "/hw/exo_drives.json";
  if (a.count("can-plugin")) o.plugin = a["can-plugin"];
  if (a.count("can-interface")) o.interface = a["can-interface"];
  if (a.count("protocol")) o.protocol_path = a["protocol"];
  if (a.count("model")) o.model_path = a["model"];
  if (a.count("fault")) {
    o.fault = exo::hw::ParseDriveFault(a["fault"]);
    if (!o.fault) {
      throw UsageError("--fault '" + a["fault"] +
                       "': expected heartbeat-loss, emcy, bus-off or stuck-joint");
    }
    if (!a.count("fault-at")) {
      throw UsageError("--fault needs --fault-at SECONDS");
    }
  }
  if (a.count("fault-joint")) o.fault_joint = a["fault-joint"];
  o.fault_at_s = Number(a, "fault-at", 5, 0, 3600);
  o.seed = static_cast<uint64_t>(Number(a, "seed", 1, 0, 1e15));
  o.seconds = Number(a, "seconds", 0, 0, 86400);
  o.start_phase = Number(a, "phase", 0, 0, 0.999999);
  o.sim_dt = Number(a, "sim-dt", 0.005, 0.005, 0.05);
  o.status_every_s = Number(a, "status-every", 0, 0, 3600);
  if (a.count("wearer")) {
    const std::string w = a["wearer"];
    if (w == "auto") {
      o.wearer = exo::app::WearerChoice::kAuto;
    } else if (w == "reference") {
      o.wearer = exo::app::WearerChoice::kReference;
    } else if (w == "bdmg") {
      o.wearer = exo::app::WearerChoice::kBdmg;
    } else {
      throw UsageError("--wearer '" + w + "': expected auto, reference or bdmg");
    }
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  QLoggingCategory::setFilterRules("qt.canbus.plugins.virtualcan.info=false");
  exo::app::HilOptions options;
  try {
    options = Parse(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "exobalance-drive-sim: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    const exo::hw::HwConfig config = exo::hw::LoadHwConfig(options.config_path);
    auto gait = std::make_shared<const exo::ReferenceGait>(
        exo::ReferenceGait::LoadDeepMimic(exo::DefaultGaitPath()));
    exo::app::HilSimulation hil(options, config, gait);
    exo::hw::CanBusOptions bus_options = exo::hw::CanBusOptions::FromSettings(config.bus);
    bus_options.plugin = options.plugin;
    bus_options.interface = options.interface;
    exo::hw::CanBus bus(bus_options, hil.Participants());
    std::printf(
        "ready: %zu drives and %zu sensor nodes on %s (%s, SYNC from the master)%s\n",
        std::size_t{4}, config.sensors.size(), bus.Describe().c_str(), options.config_path.c_str(),
        options.fault
            ? (std::string(", fault ") + std::string(exo::hw::DriveFaultName(*options.fault)) +
               " on " + options.fault_joint + " at +" + std::to_string(options.fault_at_s) + " s")
                  .c_str()
            : "");
    std::fflush(stdout);
    hil.Start();
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    QTimer poll;
    QObject::connect(&poll, &QTimer::timeout, &app, [&] {
      if (g_quit) {
        app.quit();
      }
    });
    poll.start(50);
    if (options.seconds > 0) {
      QTimer::singleShot(static_cast<int>(1000 * options.seconds), &app, &QCoreApplication::quit);
    }
    const int rc = app.exec();
    hil.Stop();
    const exo::hw::CanBusStats s = bus.Stats();
    std::printf("stopped: %llu frames received, %llu sent, %llu failed\n",
                static_cast<unsigned long long>(s.rx_frames),
                static_cast<unsigned long long>(s.tx_frames),
                static_cast<unsigned long long>(s.tx_failed));
    std::fflush(stdout);
    return rc;  // the bus goes first (declared last), then the nodes
  } catch (const std::exception& e) {
    std::cerr << "exobalance-drive-sim: " << e.what() << "\n";
    return 1;
  }
}
