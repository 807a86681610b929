#pragma once
// Simulated CiA 402 servo drive (the slave side, shared by exobalance-drive-sim and the tests):
// CANopen slave (NMT, SDO server, PDOs, heartbeat producer/consumer, EMCY) plus the CiA 402
// state machine, cyclic synchronous position mode (0x6060 = 8) following the target through
// a rate-limited second-order position loop, the abort-connection reaction 0x6007 when the
// master's heartbeat is lost, and fault injection (heartbeat-loss, emcy, bus-off, stuck-joint).
//
// Threads: OnStart/OnFrame/Poll run in the bus I/O thread (CanBus). Status(), InjectFault(),
// ScheduleFault() and ClearInjectedFaults() may be called from any thread.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/hw/canopen_slave.h"
#include "core/hw/cia402.h"
#include "core/hw/object_dictionary.h"

namespace exo::hw {

struct JointDriveConfig;

/// Faults the simulator can inject.
enum class DriveFault : uint8_t {
  kHeartbeatLoss,  ///< stops producing heartbeats; keeps working otherwise
  kEmcy,           ///< over-current: EMCY 0x2310, fault reaction, Fault state
  kBusOff,         ///< goes silent (no transmit, no receive) as a bus-off controller
  kStuckJoint,     ///< the joint stops moving whatever the command (no fault reported)
};
/// "heartbeat-loss", "emcy", "bus-off", "stuck-joint".
std::string_view DriveFaultName(DriveFault f);
/// Inverse of DriveFaultName; nullopt for other text.
std::optional<DriveFault> ParseDriveFault(std::string_view name);

/// Construction parameters. Positions in drive counts.
struct DriveNodeParams {
  uint8_t node_id = 1;
  std::string device_name = "ExoBalance simulated drive";  ///< 0x1008
  int32_t initial_position_counts = 0;
  double natural_frequency_hz = 8.0;  ///< position loop bandwidth
  double damping = 1.0;
  double max_velocity_counts_s = 1.0e6;  ///< hardware limit (0x607F lowers it)
  double max_accel_counts_s2 = 2.0e7;
  double following_window_counts = 5000;  ///< statusword bit 13 beyond this error

  /// Parameters matching a configured joint (name "ExoBalance sim drive <joint>", limits
  /// from the joint's velocity limit, start at the joint's zero).
  static DriveNodeParams FromConfig(const JointDriveConfig& joint);
};

/// Snapshot of a drive for other threads.
struct DriveNodeStatus {
  Cia402State state = Cia402State::kNotReadyToSwitchOn;
  NmtState nmt = NmtState::kBootUp;
  uint16_t statusword = 0;
  uint16_t controlword = 0;
  int8_t mode = 0;
  int32_t position_counts = 0;
  int32_t velocity_counts_s = 0;
  int32_t target_counts = 0;  ///< target latched at the last SYNC
  int16_t torque_per_mille = 0;
  uint16_t error_code = 0;  ///< 0x603F
  uint64_t sync_count = 0;
  int abort_reactions = 0;  ///< times the 0x6007 reaction was applied
  bool master_lost = false;
  bool heartbeat_muted = false;
  bool silent = false;
  bool stuck = false;
};

class DriveNode final : public CanParticipant {
 public:
  explicit DriveNode(DriveNodeParams params);

  void OnStart(BusTime now, CanFrameSink& out) override;
  void OnFrame(const CanFrame& frame, BusTime now, CanFrameSink& out) override;
  void Poll(BusTime now, CanFrameSink& out) override;

  uint8_t node_id() const { return params_.node_id; }
  /// Any thread.
  DriveNodeStatus Status() const;
  /// Any thread: injects `fault` at the next Poll.
  void InjectFault(DriveFault fault);
  /// Any thread: injects `fault` `after` the node started (OnStart).
  void ScheduleFault(DriveFault fault, std::chrono::milliseconds after);
  /// Any thread: ends injected heartbeat-loss, bus-off and stuck-joint (an EMCY fault stays
  /// until the master resets it).
  void ClearInjectedFaults();

 private:
  static ObjectDictionary MakeDictionary(const DriveNodeParams& params);
  void ResetApplication();
  void Apply(DriveFault fault, CanFrameSink& out);
  void EnterFault(uint16_t error_code, uint8_t error_register, CanFrameSink& out,
                  bool send_emcy = true);
  void ProcessControlword(CanFrameSink& out);
  void ApplyAbortConnection(CanFrameSink& out);
  void OnSync();
  void Integrate(double dt);
  void UpdateObjects();
  void Publish();

  DriveNodeParams params_;
  ObjectDictionary od_;
  CanOpenSlave slave_;
  Cia402State state_ = Cia402State::kNotReadyToSwitchOn;
  uint16_t prev_cw_ = 0;
  double position_ = 0;  // counts
  double velocity_ = 0;  // counts/s
  double accel_ = 0;
  double target_ = 0;  // latched at SYNC
  double target_velocity_ = 0;
  bool stuck_ = false;
  bool heartbeat_muted_ = false;
  bool started_ = false;
  BusTime start_time_{};
  BusTime last_poll_{};
  uint64_t sync_count_ = 0;
  int abort_reactions_ = 0;

  std::atomic<uint32_t> requested_faults_{0};  // bit per DriveFault
  std::atomic<bool> clear_requested_{false};
  mutable std::mutex mutex_;  // guards status_ and scheduled_
  DriveNodeStatus status_;
  std::vector<std::pair<DriveFault, std::chrono::milliseconds>> scheduled_;
};

}  // namespace exo::hw
