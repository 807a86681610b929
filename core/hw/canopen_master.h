#pragma once
// CANopen master of the exoskeleton (CiA 301 + CiA 402), as a CanParticipant on a CanBus:
// NMT (reset communication, wait for boot-up, start), SDO client for configuration
// (core/hw/master_setup.h; never in the control loop), SYNC producer at the control period,
// heartbeat producer (bus.master_heartbeat) and consumer of every slave
// (bus.consumer_timeout <= 300 ms), EMCY consumer with decoded codes, the CiA 402 enable
// sequence / quick stop / fault reset / shutdown per drive through the RPDO controlword, CSP
// targets and actuals in joint units through each JointDriveConfig.
//
// Threads:
//  - bus I/O thread: OnStart/OnFrame/Poll/OnBusFault (called by CanBus).
//  - control thread: WriteTargets, LatestActuals, LatestSensors, RequestQuickStop,
//    TakeEvents, phase() — noexcept, no allocation; short mutexes only.
//  - a setup thread (app, CLI, tests): Request*, WaitForPhase, ReadSdo/WriteSdo, DeviceName —
//    these allocate and may block the caller; never call them from the control or I/O thread.
//
// Targets written in tick k reach the drives' position loops at SYNC k + 1 (SYNC first, then
// RPDOs, applied by the drives at the next SYNC): one period of deterministic latency. The
// master reports faults (events + DriveFlags); the safety policy (hold, stop) is the
// backend's, except that a drive that drops out of Operation enabled is not re-enabled
// without RequestEnable.

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "core/hw/can_frame.h"
#include "core/hw/cia402.h"
#include "core/hw/drive_config.h"
#include "core/hw/event_queue.h"
#include "core/hw/heartbeat_consumer.h"
#include "core/hw/master_setup.h"
#include "core/hw/nmt.h"
#include "core/hw/sdo_client.h"
#include "core/hw/sensor_frames.h"
#include "core/session/session_event.h"

namespace exo::hw {

/// Lifecycle of the master.
enum class MasterPhase : uint8_t {
  kIdle,
  kBooting,
  kConfiguring,
  kEnabling,
  kOperational,
  kQuickStop,
  kStopping,
  kStopped,
  kFailed
};
std::string_view MasterPhaseName(MasterPhase p);

/// Per-drive condition bits of DriveActual::flags.
enum DriveFlags : uint32_t {
  kDriveHeartbeatLost = 1u << 0,
  kDriveFault = 1u << 1,           ///< CiA 402 Fault or Fault reaction active
  kDriveEmcy = 1u << 2,            ///< an EMCY with an error code arrived (until fault reset)
  kDriveFollowingError = 1u << 3,  ///< statusword bit 13
  kDriveTargetClamped = 1u << 4,   ///< the last command was outside the position limits
  kDriveStale = 1u << 5,           ///< no TPDO for 3 SYNC periods while running
  kDriveNotEnabled = 1u << 6,      ///< not in Operation enabled
  kDriveBusFault = 1u << 7,        ///< the bus reported bus-off / disconnect
};

/// One drive, in joint units (model convention, core/gait/joints.h).
struct DriveActual {
  double position_rad = 0;
  double velocity_rad_s = 0;
  double torque_nm = 0;
  double target_rad = 0;  ///< last target sent
  Cia402State state = Cia402State::kUnknown;
  NmtState nmt = NmtState::kBootUp;
  uint16_t statusword = 0;
  uint16_t error_code = 0;  ///< last EMCY / 0x603F code
  uint32_t flags = kDriveNotEnabled;
};

/// Snapshot for the control loop, indexed by ExoJoint.
struct JointActuals {
  std::array<DriveActual, kExoJointCount> drive{};
  double time_s = 0;  ///< master time of the last update
  uint64_t sync_count = 0;
  MasterPhase phase = MasterPhase::kIdle;
  bool AllEnabled() const {
    for (const DriveActual& d : drive) {
      if (d.state != Cia402State::kOperationEnabled) {
        return false;
      }
    }
    return true;
  }
  uint32_t AnyFlags() const {
    uint32_t f = 0;
    for (const DriveActual& d : drive) {
      f |= d.flags;
    }
    return f;
  }
};

/// Latest sensor readings: insoles [0 right, 1 left], cuffs by ForceLeg value.
struct SensorActuals {
  std::array<InsoleReading, 2> insole{};
  std::array<bool, 2> insole_valid{};
  std::array<CuffReading, 4> cuff{};
  std::array<bool, 4> cuff_valid{};
  double time_s = 0;
};

class CanOpenMaster final : public CanParticipant {
 public:
  explicit CanOpenMaster(const HwConfig& config);
  ~CanOpenMaster() override;

  // ---- setup thread ----
  /// Resets communication of every configured node, waits for the boot-ups, configures them
  /// by SDO, starts them (NMT) and enables the drives. Progress: phase(), events.
  void RequestBoot();
  /// Enables the drives again (after a quick stop or a drive that dropped out).
  void RequestEnable();
  /// Resets the drives in Fault (0 -> 1 edge of controlword bit 7), then enables them.
  void RequestFaultReset();
  /// Orderly stop: disable the drives, release their heartbeat consumer, NMT pre-operational,
  /// SYNC off. Ends in kStopped.
  void RequestShutdown();
  /// Blocks until phase() == `phase` (true) or `timeout` passes / the master fails (false).
  bool WaitForPhase(MasterPhase phase, std::chrono::milliseconds timeout) const;
  /// Queues an SDO transfer to any node (1..127); the future is fulfilled in the I/O thread.
  std::future<SdoResult> ReadSdo(uint8_t node, uint16_t index, uint8_t sub);
  std::future<SdoResult> WriteSdo(uint8_t node, uint16_t index, uint8_t sub,
                                  std::vector<uint8_t> data);
  /// 0x1008 of a drive as read at boot ("" before).
  std::string DeviceName(ExoJoint joint) const;

  // ---- control thread ----
  /// Target angles (rad) and velocities (rad/s, feed-forward where the profile maps one) for
  /// the next SYNC, indexed by ExoJoint. Clamped to the configured limits. A command that is
  /// not renewed before the following SYNC keeps its position with zero feed-forward.
  void WriteTargets(const std::array<double, kExoJointCount>& q_rad,
                    const std::array<double, kExoJointCount>& qd_rad_s) noexcept;
  JointActuals LatestActuals() const noexcept;
  SensorActuals LatestSensors() const noexcept;
  /// Quick stop of every drive at the next SYNC; wait-free. Leave with RequestEnable.
  void RequestQuickStop() noexcept;
  /// Moves up to `max` events into `out` (Backend::TakeEvents).
  std::size_t TakeEvents(SessionEvent* out, std::size_t max) noexcept {
    return events_.Take(out, max);
  }
  MasterPhase phase() const noexcept { return phase_.load(); }
  uint64_t dropped_events() const { return events_.overflows(); }

  // ---- bus I/O thread ----
  void OnStart(BusTime now, CanFrameSink& out) override;
  void OnFrame(const CanFrame& frame, BusTime now, CanFrameSink& out) override;
  void Poll(BusTime now, CanFrameSink& out) override;
  void OnBusFault(BusFault fault, BusTime now) override;

 private:
  struct SdoJob {
    SetupStep step;
    std::function<void(const SdoResult&)> done;
  };
  struct SdoChannel {
    SdoChannel(uint8_t node, std::chrono::milliseconds timeout) : client(node, timeout) {}
    SdoClient client;
    std::deque<SdoJob> queue;
    std::function<void(const SdoResult&)> done;  // of the transfer in progress
  };
  struct Slave {
    uint8_t node = 0;
    bool drive = false;
    int index = 0;      // ExoJoint, or index into config_.sensors
    std::string label;  // "right_hip (node 1)"
    HeartbeatConsumer heartbeat;
    bool booted = false;
    bool present = false;  // booted in time (sensors may be missing)
    int pending = 0;       // setup steps not yet done
  };
  struct DriveRuntime {
    const JointDriveConfig* cfg = nullptr;
    const DriveProfile* profile = nullptr;
    Slave* slave = nullptr;
    Cia402State state = Cia402State::kUnknown;
    uint16_t statusword = 0;
    uint16_t controlword = 0;
    uint16_t error_code = 0;
    int32_t position = 0;
    int32_t velocity = 0;
    int16_t torque = 0;
    int32_t target = 0;
    int32_t target_velocity = 0;
    bool reset_fault = false;
    bool reached = false;  // reached Operation enabled since the last enable request
    bool dropped = false;  // left it afterwards: hold off until RequestEnable
    bool emcy = false;
    bool clamped = false;
    bool bus_fault = false;
    BusTime last_tpdo{};
    std::string device_name;
  };
  struct Command {
    std::array<double, kExoJointCount> q{};
    std::array<double, kExoJointCount> qd{};
    uint64_t seq = 0;
  };

  // canopen_master.cpp
  void SetPhase(MasterPhase p);
  void Event(EventType type, int32_t code, double value, const char* fmt, ...)
      __attribute__((format(printf, 5, 6)));
  void Post(std::function<void(BusTime, CanFrameSink&)> fn);
  void Submit(uint8_t node, SdoJob job);
  std::future<SdoResult> QueueSdo(uint8_t node, SetupStep step);
  void ServiceSdo(BusTime now, CanFrameSink& out);
  void StartNextSdo(SdoChannel& ch, BusTime now, CanFrameSink& out);
  void CancelSdo(const std::string& why);
  void OnSetupResult(Slave& s, SetupTag tag, const SdoResult& r);
  void StartBoot(BusTime now, CanFrameSink& out);
  void StartConfiguring();
  void StepPhase(BusTime now, CanFrameSink& out);
  void OnHeartbeatFrame(Slave& s, NmtState state, BusTime now);
  void CheckHeartbeats(BusTime now);
  void BeginEnable(BusTime now);
  Slave* FindSlave(uint8_t node);
  // master_cycle.cpp
  void RunCycle(BusTime now, CanFrameSink& out);
  Cia402State TargetStateOf(const DriveRuntime& d) const;
  void OnTpdo(DriveRuntime& d, int pdo, const CanFrame& frame, BusTime now);
  void OnSensorTpdo(const Slave& s, int pdo, const CanFrame& frame, BusTime now);
  void UpdateDriveState(DriveRuntime& d, uint16_t statusword);
  void Publish(BusTime now);

  const HwConfig config_;
  const BusTime t0_;
  std::vector<Slave> slaves_;  // drives first (by ExoJoint), then sensors
  std::array<DriveRuntime, kExoJointCount> drives_{};
  std::map<uint8_t, SdoChannel> channels_;

  // I/O thread state
  BusTime deadline_{};
  BusTime last_now_{};  // time of the current callback
  BusTime next_sync_{};
  BusTime next_heartbeat_{};
  bool sync_active_ = false;
  bool started_ = false;
  uint64_t sync_count_ = 0;
  uint64_t seq_at_enable_ = 0;
  uint64_t last_command_seq_ = 0;
  bool releasing_ = false;
  bool dirty_ = false;
  SensorActuals sensors_work_{};

  // thread handoffs
  std::atomic<MasterPhase> phase_{MasterPhase::kIdle};
  mutable std::mutex phase_mutex_;
  mutable std::condition_variable phase_cv_;
  std::atomic<bool> quick_stop_request_{false};
  mutable std::mutex inbox_mutex_;
  std::vector<std::function<void(BusTime, CanFrameSink&)>> inbox_;
  mutable std::mutex command_mutex_;
  Command command_;
  mutable std::mutex snapshot_mutex_;
  JointActuals actuals_;
  SensorActuals sensors_;
  std::array<std::string, kExoJointCount> device_names_;
  EventQueue events_;
};

}  // namespace exo::hw
