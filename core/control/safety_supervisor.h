#pragma once
// The safety supervisor between every controller and the backend (simulation and hardware).
// Each check has a defined reaction within the tick that detects it; "hold" replaces this tick's
// exo command by the measured position (zero velocity) and the session goes on, "stop" holds
// the backend (hardware: CiA 402 quick stop) and ends the session as a fault:
//   non-finite command ............................ hold
//   target outside the joint's range .............. clamp to the range
//   target step above the command-rate limit ...... clamp the step
//   interaction force above the safety threshold .. warn (180 N, paper §6 Experiment 2)
//   interaction force above the wearer's limit .... hold (310 N: f_max of the hip, §2.2, + 10 N)
//   measured joint speed above its limit .......... stop
//   control-loop overruns in a row ................ stop
//   backend health: heartbeat lost, EMCY, bus error  stop
// An event is due at the onset of each condition (SafetyVerdict::onset), not on every tick: when
// it is this tick's verdict after event_quiet_ticks without it.
// "warn" records the event and leaves the command as it is. Decision: the safety threshold warns
// and does not hold. In the paper, 180 N is where the corrector takes over (Experiment 2: the
// BDMG went above 180 N and the corrected command kept the force within 205 N), and a hold
// there takes that over from the controller; freezing the exo joints in the middle of a step
// stops the walk while the wearer's strap force stays. Why both, and what was measured:
// docs/decisions/safety-supervisor.md.

#include <array>
#include <cstdint>

#include "core/control/recognizer_input.h"
#include "core/control/robot_state.h"

namespace exo {

/// Limits of one exoskeleton joint, model convention (core/gait/joints.h), rad and rad/s.
struct JointSafetyLimits {
  double q_min = -2.0, q_max = 0.55;
  double speed_max = 8.0;         ///< measured |q̇| above this holds
  double max_step = 0.1;          ///< largest target change per tick (rad): 5 rad/s at 50 Hz
};

/// All limits. Defaults: the MJCF's exo joint ranges less a margin, the drives' speed.
struct SafetyLimits {
  std::array<JointSafetyLimits, kExoJointCount> joints = {{
      {-2.0, 0.55, 8.0, 0.1}, {-2.0, 0.55, 8.0, 0.1},  // hips (flexion is negative)
      {0.0, 2.3, 8.0, 0.15}, {0.0, 2.3, 8.0, 0.15}}};  // knees
  double force_threshold_n = kForceSafetyThresholdN;       ///< interaction-force safety threshold: warn above, N
  /// interaction force above which the exo holds, N: the hip's f_max with 10 N for sensor
  /// noise (the simulated strap saturates at f_max, which rounding can put a hair above)
  double force_hold_n = kFMaxHipN + 10;
  int max_consecutive_overruns = 3;
  /// a condition seen again within this many ticks is the same episode (no new event);
  /// 50 = 1 s at the 50 Hz control rate
  int event_quiet_ticks = 50;
};

/// What the backend reports of itself (hardware: CANopen heartbeats, EMCY, bus state).
struct BackendHealth {
  bool heartbeat_lost = false;
  bool emcy = false;
  bool bus_error = false;
  uint16_t emcy_code = 0;
};

/// The reaction decided for this tick, in increasing severity.
enum class SafetyReaction { kNone, kWarn, kClamped, kHold, kStop };

/// Verdict of one check. `message` is a static string a clinician can read.
struct SafetyVerdict {
  SafetyReaction reaction = SafetyReaction::kNone;
  int code = 0;                 ///< SafetyCode
  const char* message = "";
  bool onset = false;           ///< the condition began this tick (emit one event, not one per tick)
  /// |F| above SafetyLimits::force_threshold_n this tick, whatever the reaction reported (a
  /// rate clamp or a hold outranks the warning in `reaction`).
  bool force_above_threshold = false;
};

/// Stable codes of safety conditions (stored as event codes).
enum SafetyCode : int {
  kSafetyOk = 0, kSafetyNonFinite = 1, kSafetyRange = 2, kSafetyRate = 3, kSafetySpeed = 4,
  kSafetyForce = 5, kSafetyOverrun = 6, kSafetyHeartbeat = 7, kSafetyEmcy = 8, kSafetyBus = 9,
  kSafetyForceLimit = 10, kSafetyCodeCount
};

/// Checks and, for clamps, edits the command. Control thread; never allocates or throws.
class SafetySupervisor {
 public:
  explicit SafetySupervisor(SafetyLimits limits = {}) : limits_(limits) { Reset(); }
  /// Call once per tick after the controller. `targets` may be clamped in place; `overrun` is
  /// whether the previous tick missed its deadline.
  SafetyVerdict Check(const RobotState& state, const BackendHealth& health, bool overrun,
                      JointTargets* targets) noexcept;
  /// Forget the previous command and the conditions seen (session start).
  void Reset() noexcept;
  const SafetyLimits& Limits() const { return limits_; }

 private:
  SafetyLimits limits_;
  std::array<double, kExoJointCount> last_{};
  bool have_last_ = false;
  int overruns_in_row_ = 0;
  int64_t tick_ = 0;
  std::array<int64_t, kSafetyCodeCount> last_seen_{};  ///< tick each code was last the verdict
};

}  // namespace exo
