#pragma once
// Simulated sensor node: a pressure insole (4..8 cells) or a cuff force sensor, as a CANopen
// slave whose synchronous TPDOs carry the values the host last set (MuJoCo supplies them in
// the drive simulator). Frame layout: core/hw/sensor_frames.h and core/hw/README.md.
//
// Threads: OnStart/OnFrame/Poll in the bus I/O thread; Set*, InjectFault, ClearInjectedFaults
// and nmt_state from any thread.

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>

#include "core/hw/canopen_slave.h"
#include "core/hw/drive_config.h"
#include "core/hw/drive_node.h"
#include "core/hw/object_dictionary.h"
#include "core/hw/sensor_frames.h"

namespace exo::hw {

class SensorNode final : public CanParticipant {
 public:
  explicit SensorNode(const SensorNodeConfig& config);

  void OnStart(BusTime now, CanFrameSink& out) override;
  void OnFrame(const CanFrame& frame, BusTime now, CanFrameSink& out) override;
  void Poll(BusTime now, CanFrameSink& out) override;

  const SensorNodeConfig& config() const { return config_; }
  /// Any thread: cell pressures in kPa (cells beyond config().cells are ignored).
  void SetInsolePressures(const std::array<double, kMaxInsoleCells>& kpa);
  /// Any thread: cuff force (N, segment joint frame) and CuffStatusBits.
  void SetCuffForce(const std::array<double, 3>& force_n, uint8_t status = 0);
  /// Any thread: kHeartbeatLoss or kBusOff (others are ignored by a sensor).
  void InjectFault(DriveFault fault);
  void ClearInjectedFaults();
  /// Any thread.
  NmtState nmt_state() const { return nmt_.load(); }
  uint64_t sync_count() const { return syncs_.load(); }

 private:
  static ObjectDictionary MakeDictionary(const SensorNodeConfig& config);
  void CopyValuesToDictionary();

  SensorNodeConfig config_;
  ObjectDictionary od_;
  CanOpenSlave slave_;
  uint8_t sequence_ = 0;
  std::atomic<NmtState> nmt_{NmtState::kBootUp};
  std::atomic<uint64_t> syncs_{0};
  std::atomic<uint32_t> requested_faults_{0};
  std::atomic<bool> clear_requested_{false};
  mutable std::mutex mutex_;  // guards the values below
  std::array<double, kMaxInsoleCells> pressure_kpa_{};
  std::array<double, 3> force_n_{};
  uint8_t status_ = 0;
};

}  // namespace exo::hw
