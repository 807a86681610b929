#pragma once
// CiA 402 drive state machine (CiA 402-2 §6.2): statusword 0x6041 decoded into the state, the
// controlword 0x6040 commands, the controlword a master sends to move a drive towards a target
// state, and the controlword-driven transitions a drive applies (used by the simulator).

#include <cstdint>
#include <string_view>

namespace exo::hw {

enum class Cia402State : uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
  kUnknown
};

/// "Not ready to switch on", "Switch on disabled", ... "Fault".
std::string_view Cia402StateName(Cia402State s);

/// Statusword bits.
enum StatuswordBits : uint16_t {
  kSwReadyToSwitchOn = 1u << 0,
  kSwSwitchedOn = 1u << 1,
  kSwOperationEnabled = 1u << 2,
  kSwFault = 1u << 3,
  kSwVoltageEnabled = 1u << 4,
  kSwQuickStop = 1u << 5,
  kSwSwitchOnDisabled = 1u << 6,
  kSwWarning = 1u << 7,
  kSwRemote = 1u << 9,
  kSwTargetReached = 1u << 10,
  kSwInternalLimit = 1u << 11,
  kSwTargetIgnored = 1u << 12,  ///< CSP: drive does not follow the target
  kSwFollowingError = 1u << 13,
};

/// State from a statusword (bits 0, 1, 2, 3, 5, 6).
Cia402State DecodeStatusword(uint16_t statusword);
/// Statusword bits 0..6 of a state (bit 4 "voltage enabled" set in powered states); the
/// drive ORs in bits 7..15.
uint16_t StatuswordOf(Cia402State s);

/// Controlword commands.
enum class Cia402Command : uint8_t {
  kShutdown,
  kSwitchOn,
  kEnableOperation,
  kDisableVoltage,
  kQuickStop,
  kDisableOperation,
  kFaultReset,
  kNone
};
/// Controlword value of a command (fault reset: bit 7, a rising edge is needed).
uint16_t ControlwordOf(Cia402Command c);
/// Command encoded by a controlword (bits 0..3, 7), ignoring the fault-reset edge.
Cia402Command DecodeControlword(uint16_t controlword);

/// Next controlword a master sends to a drive in `current` to move it one transition towards
/// `target` (kOperationEnabled, kSwitchedOn, kReadyToSwitchOn, kSwitchOnDisabled or
/// kQuickStopActive). In kFault it only resets the fault if `reset_faults` is set, producing
/// the 0 → 1 edge of bit 7 from `previous`. Waits (sends 0) in transient states.
uint16_t ControlwordToward(Cia402State current, Cia402State target, uint16_t previous,
                           bool reset_faults);

/// Quick stop option code 0x605A: true if the drive stays in Quick stop active (5..8) after
/// stopping, false if it then goes to Switch on disabled (0..4).
constexpr bool QuickStopStays(int16_t option) { return option >= 5 && option <= 8; }

/// Drive side: the state after controlword `cw` (previous `prev_cw`) in state `s`, for the
/// transitions a controlword triggers (2..12, 15, 16; 3 and 4 at once for 0x0F in Ready to
/// switch on). Automatic transitions (0, 1, 13, 14, quick stop completion) are the drive's.
Cia402State ApplyControlword(Cia402State s, uint16_t cw, uint16_t prev_cw, int16_t qs_option);

}  // namespace exo::hw
