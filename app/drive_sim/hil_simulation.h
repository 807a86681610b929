#pragma once
// Hardware-in-the-loop simulation behind exobalance-drive-sim: the four simulated CiA 402
// drives and the sensor nodes of the configuration (core/hw DriveNode, SensorNode) on a CAN
// bus, coupled to the MuJoCo human-exoskeleton model (core/sim ExoSimulation):
//  - each physics tick, the drives' actual positions and velocities become the PD targets of
//    the exo joints in MuJoCo (the drive dynamics are the DriveNode's own position loop);
//  - the wearer's other joints follow the wearer model (the BDMG when a model exists, else the
//    reference), and freeze while the drives are not all in Operation enabled;
//  - the model's four sole touch sensors per foot are mapped onto the configured insole cells
//    (bilinear pressure field over the sole, sampled at each cell), the interaction force of
//    the InteractionForceModel goes to the cuff of its segment;
//  - perturbation protocols act in the model; faults are injected into one drive `fault_at_s`
//    after the drives were first enabled.
// The model starts (Reset at start_phase) when all four drives first reach Operation enabled,
// and again when they are enabled after a fall.
//
// Threads: the bus I/O thread runs the nodes (CanBus); this class steps MuJoCo in real time on
// its own std::thread and talks to the nodes only through their thread-safe setters/Status().

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app/wiring/controllers.h"
#include "core/hw/drive_config.h"
#include "core/hw/drive_node.h"
#include "core/hw/sensor_node.h"
#include "core/sim/exo_simulation.h"

namespace exo::app {

/// Command-line settings of the simulator.
struct HilOptions {
  std::string config_path;  ///< exobalance-hw/1 file (resources/hw/exo_drives.json)
  std::string plugin = "virtualcan";
  std::string interface = "can0";
  std::optional<std::string> protocol_path;  ///< perturbations applied in the model
  uint64_t seed = 1;
  std::optional<hw::DriveFault> fault;
  std::string fault_joint = "right_knee";
  double fault_at_s = 5;   ///< after the drives were first enabled, s
  double seconds = 0;      ///< stop after this wall time (0: until SIGINT/SIGTERM)
  double start_phase = 0;  ///< reference phase of the model at its reset
  double sim_dt = 0.005;   ///< coupling period (MuJoCo steps per drive read), s
  WearerChoice wearer = WearerChoice::kAuto;
  std::optional<std::string> model_path;  ///< BDMG model for the wearer
  double status_every_s = 0;              ///< print a status line this often (0: only on changes)
};

class HilSimulation {
 public:
  /// Loads the model, builds the nodes (drives start at the model's reset pose). Throws.
  HilSimulation(const HilOptions& options, const hw::HwConfig& config,
                std::shared_ptr<const ReferenceGait> gait);
  ~HilSimulation();

  /// Drives, then sensors; they must outlive the bus.
  std::vector<hw::CanParticipant*> Participants() const;
  /// Starts the real-time physics thread.
  void Start();
  /// Stops and joins it.
  void Stop();

 private:
  void Loop();
  void Tick();
  void FeedSensors();
  void ReportDrives(bool force);
  void Log(const char* fmt, ...) const __attribute__((format(printf, 2, 3)));

  HilOptions options_;
  hw::HwConfig config_;
  std::shared_ptr<const ReferenceGait> gait_;
  std::unique_ptr<ExoSimulation> sim_;
  ControllerSet wearer_;
  std::vector<std::unique_ptr<hw::DriveNode>> drives_;  // by ExoJoint
  std::vector<std::unique_ptr<hw::SensorNode>> sensors_;
  std::array<int, 8> touch_adr_{};  // sensordata address: right hm, hl, tm, tl, left hm, ...
  std::array<std::array<double, 2>, 4> corner_{};  // insole frame (x from heel, y left): r hm..
  std::array<std::array<double, 2>, 4> corner_left_{};
  int fault_drive_ = -1;

  // physics thread
  RobotState state_;
  JointTargets targets_;
  JointTargets frozen_;
  std::vector<float> observation_;
  bool running_ = false;  // the model has been reset and steps
  bool was_enabled_ = false;
  bool fault_done_ = false;
  double enabled_wall_s_ = 0;
  double last_status_s_ = 0;
  std::array<hw::Cia402State, kExoJointCount> last_state_{};
  std::array<int, kExoJointCount> last_aborts_{};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace exo::app
