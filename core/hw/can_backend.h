#pragma once
// The exoskeleton over CAN as a session backend (DESIGN.md "Hardware behind an interface"):
// the same exo::Backend as the MuJoCo SimBackend, chosen at run time. Owns the CanBus (plugin
// and interface are configuration: socketcan/can0 on the clinic machine, virtualcan here), the
// CanOpenMaster and a FrameAudit on the master's bus.
//
// Lifecycle (setup thread, never the control thread): construct → Connect() (boot, SDO
// configuration, enable; blocking with timeouts; throws CanBackendError with the master's
// reason) → a SessionRunner ticks Read/Apply/Health/TakeEvents/Hold on its control thread →
// Shutdown() (drives disabled, heartbeat consumers released, nodes pre-operational). The
// destructor shuts down if needed and destroys the bus before the master.
//
// What Read() fills (core/hw/insole_support.h says which point each balance number uses):
//  - the four exo joints: measured by the drives (position and velocity actual, joint units);
//  - the wearer's other 26 joints: NOT measured on this bus. They are the reference gait at
//    the session phase when a gait is given (else zero). The BDMG (controller and wearer model)
//    takes all 30 joints as input, so on hardware it sees the reference for those joints;
//  - pelvis: position from leg odometry (stance foot fixed on the ground), height from the
//    stance leg, velocity from the odometry, orientation upright, gyro zero (no IMU);
//  - CoP, support polygon, ZMP := CoP, XCoM margin, b: from the insoles;
//  - interaction force vector / magnitude / segment: from the cuffs;
//  - fallen: never set (a fall cannot be seen without an IMU; the operator's e-stop remains).
//
// Safety (paper §6, issue part 4), evaluated in Read() on the control thread:
//  - Health(): heartbeat lost (master consumer, <= 300 ms), EMCY or a drive in Fault, bus
//    error (bus-off/disconnect from the transport, or no TPDO from a drive for the stale
//    timeout, which is how a bus-off drive looks from the master's side). The SessionRunner's
//    SafetySupervisor turns each into kStop → Hold() → CiA 402 quick stop of every drive.
//  - Read() returns kFault for what Health() cannot express: a drive that does not follow its
//    command (CSP statusword bit 12 clear: stuck joint), a following error that lasts longer
//    than the following-error timeout, a drive that left Operation enabled, a failed master.
//    The runner then holds (quick stop) in the same tick.
//  Conditions latch until the backend is destroyed. Each raises an event with the drive named.
//
// Threads: constructor, Connect, Shutdown, TakeSetupLog, diagnostics: setup thread.
// Read/Apply/Hold/Health/TakeEvents: the control thread (never allocate, throw or block).

#include <atomic>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/control/backend.h"
#include "core/control/balance_flag.h"
#include "core/control/touchdown_counter.h"
#include "core/gait/reference_gait.h"
#include "core/hw/can_bus.h"
#include "core/hw/canopen_master.h"
#include "core/hw/drive_config.h"
#include "core/hw/frame_audit.h"
#include "core/hw/insole_support.h"

namespace exo::hw {

/// Connect failed: what() names the bus, the phase and the master's reason.
class CanBackendError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Settings of the backend (the bus itself is in HwConfig).
struct CanBackendOptions {
  /// Plugin and interface; empty: those of the configuration's "bus" object.
  std::string plugin;
  std::string interface;
  /// Control period, s; 0: the configuration's SYNC period. Must be a whole multiple of the
  /// SYNC period (the bus cycles at SYNC, the controller at its own rate).
  double control_period_s = 0;
  /// The wearer's joints come from here (null: zero) at start_phase + t / cycle.
  std::shared_ptr<const ReferenceGait> gait;
  double start_phase = 0;
  LegGeometry leg;
  double cell_load_threshold_kpa = 5;   ///< an insole cell carries load above this
  double interaction_min_force_n = 10;  ///< f_min: below it no interaction is active
  double stale_timeout_s = 0.05;        ///< flagged stale (no TPDO for 3 SYNC) this long: bus error
  /// statusword bit 13 (beyond the drive's following window) without a break this long: fault.
  /// Long enough for the lag of normal walking (a hip without velocity feed-forward lags its
  /// target by > 0.05 rad for ~0.4 s of each swing at 50 Hz); a stuck joint is caught at once
  /// by CSP bit 12.
  double following_error_timeout_s = 1.0;
  int debounce_ticks = 2;  ///< b follows the raw estimate after this many ticks
  CaptureConfig capture;   ///< the capture region that defines b (core/control/balance_flag.h)
};

/// When the safety chain acted (session time, s; negative: not yet).
struct CanReactionTimes {
  double condition_seen_s = -1;  ///< a fault condition was first seen by Read()
  double hold_s = -1;            ///< Hold() was called
};

class CanBackend final : public exo::Backend {
 public:
  /// Validates the options against `config`; does not open the bus. Throws CanBackendError.
  CanBackend(HwConfig config, CanBackendOptions options);
  ~CanBackend() override;
  CanBackend(const CanBackend&) = delete;
  CanBackend& operator=(const CanBackend&) = delete;

  // ---- setup thread ----
  /// Opens the bus (needs a QCoreApplication), boots, configures and enables the four drives,
  /// waiting at most `timeout` (0: the configuration's boot + enable timeouts + SDO margin).
  /// Throws CanBackendError naming the bus, the phase reached and the master's reasons.
  void Connect(std::chrono::milliseconds timeout = std::chrono::milliseconds(0));
  /// Orderly stop (master RequestShutdown); true when the drives are released in time. After
  /// Hold() it first waits (<= 1.5 s) for the quick stop to bring the joints to rest.
  bool Shutdown(std::chrono::milliseconds timeout = std::chrono::milliseconds(3000));
  /// Events the master raised while connecting (boot, device names), in order.
  std::vector<SessionEvent> TakeSetupLog();
  /// "virtualcan:can0".
  std::string Describe() const;
  CanOpenMaster& Master() { return *master_; }
  const CanOpenMaster& Master() const { return *master_; }
  const HwConfig& Config() const { return config_; }
  CanBusStats BusStats() const;
  FrameAuditStats AuditStats() const { return audit_.Stats(); }
  /// Any thread.
  CanReactionTimes ReactionTimes() const;
  /// Master time (s, its own clock) of session time 0; valid after the first Read.
  double MasterTimeAtStart() const { return master_time_at_start_.load(); }
  /// Any thread: the session clock now (s since the first Read; before it, negative).
  double SessionTimeNow() const;

  // ---- exo::Backend, control thread ----
  std::string_view Name() const override { return "hardware"; }
  double ControlPeriod() const override { return control_period_s_; }
  bool SimulatesTime() const override { return false; }
  BackendStatus Read(RobotState* state) noexcept override;
  BackendStatus Apply(const JointTargets& targets) noexcept override;
  void Hold() noexcept override;
  BackendHealth Health() const noexcept override { return health_; }
  std::size_t TakeEvents(SessionEvent* out, std::size_t max) noexcept override;

 private:
  void Raise(double t, EventType type, int32_t code, double value, const char* fmt, ...) noexcept
      __attribute__((format(printf, 6, 7)));
  void CheckDrives(const JointActuals& a, double t) noexcept;
  void FillBalance(const JointActuals& a, const SensorActuals& s, double t,
                   RobotState* state) noexcept;

  const HwConfig config_;
  const CanBackendOptions options_;
  const double control_period_s_;
  const InsoleLayout layout_;
  const BusClock::time_point master_t0_;  // ~ the master's own t0 (constructed together)
  std::unique_ptr<CanOpenMaster> master_;
  FrameAudit audit_;
  std::unique_ptr<CanBus> bus_;
  bool connected_ = false;
  std::vector<SessionEvent> setup_log_;

  // control thread
  bool started_ = false;
  bool holding_ = false;
  BusTime session_t0_{};
  BackendHealth health_;
  bool fault_ = false;
  std::array<bool, kExoJointCount> stuck_reported_{}, dropped_reported_{};
  std::array<double, kExoJointCount> stale_since_{}, following_since_{};
  bool master_failed_reported_ = false;
  // leg odometry and balance
  double pelvis_x_ = 0, pelvis_z_ = 0, pelvis_vx_ = 0, last_t_ = 0;
  int stance_ = -1;  // 0 right, 1 left
  double stance_ankle_x_ = 0;
  TouchdownCounter touchdowns_;
  DebouncedFlag zmp_inside_, balanced_;
  bool interaction_active_ = false;
  uint64_t audit_reported_ = 0;
  double audit_reported_at_ = -10;
  int cuff_faults_reported_ = 0;
  std::array<bool, 4> cuff_seen_{}, cuff_silent_{};
  std::array<uint8_t, 4> cuff_sequence_{};
  std::array<double, 4> cuff_sequence_at_{};
  std::array<SessionEvent, 64> own_events_{};
  std::size_t own_count_ = 0;
  uint64_t own_dropped_ = 0;

  // any thread
  std::atomic<double> master_time_at_start_{1e300};  // until the first Read
  std::atomic<double> condition_seen_s_{-1};
  std::atomic<double> hold_s_{-1};
};

}  // namespace exo::hw
