#include "core/hw/cia402.h"

namespace exo::hw {

std::string_view Cia402StateName(Cia402State s) {
  switch (s) {
    case Cia402State::kNotReadyToSwitchOn:
      return "Not ready to switch on";
    case Cia402State::kSwitchOnDisabled:
      return "Switch on disabled";
    case Cia402State::kReadyToSwitchOn:
      return "Ready to switch on";
    case Cia402State::kSwitchedOn:
      return "Switched on";
    case Cia402State::kOperationEnabled:
      return "Operation enabled";
    case Cia402State::kQuickStopActive:
      return "Quick stop active";
    case Cia402State::kFaultReactionActive:
      return "Fault reaction active";
    case Cia402State::kFault:
      return "Fault";
    case Cia402State::kUnknown:
      break;
  }
  return "Unknown";
}

Cia402State DecodeStatusword(uint16_t sw) {
  // CiA 402-2 table 30: masks over bits 0..3, 5, 6
  if ((sw & 0x4F) == 0x00) {
    return Cia402State::kNotReadyToSwitchOn;
  }
  if ((sw & 0x4F) == 0x40) {
    return Cia402State::kSwitchOnDisabled;
  }
  if ((sw & 0x6F) == 0x21) {
    return Cia402State::kReadyToSwitchOn;
  }
  if ((sw & 0x6F) == 0x23) {
    return Cia402State::kSwitchedOn;
  }
  if ((sw & 0x6F) == 0x27) {
    return Cia402State::kOperationEnabled;
  }
  if ((sw & 0x6F) == 0x07) {
    return Cia402State::kQuickStopActive;
  }
  if ((sw & 0x4F) == 0x0F) {
    return Cia402State::kFaultReactionActive;
  }
  if ((sw & 0x4F) == 0x08) {
    return Cia402State::kFault;
  }
  return Cia402State::kUnknown;
}

uint16_t StatuswordOf(Cia402State s) {
  switch (s) {
    case Cia402State::kNotReadyToSwitchOn:
      return 0x0000;
    case Cia402State::kSwitchOnDisabled:
      return 0x0040;
    case Cia402State::kReadyToSwitchOn:
      return 0x0021;
    case Cia402State::kSwitchedOn:
      return 0x0023 | kSwVoltageEnabled;
    case Cia402State::kOperationEnabled:
      return 0x0027 | kSwVoltageEnabled;
    case Cia402State::kQuickStopActive:
      return 0x0007 | kSwVoltageEnabled;
    case Cia402State::kFaultReactionActive:
      return 0x000F | kSwVoltageEnabled;
    case Cia402State::kFault:
      return 0x0008;
    case Cia402State::kUnknown:
      break;
  }
  return 0;
}

uint16_t ControlwordOf(Cia402Command c) {
  switch (c) {
    case Cia402Command::kShutdown:
      return 0x0006;
    case Cia402Command::kSwitchOn:
      return 0x0007;
    case Cia402Command::kEnableOperation:
      return 0x000F;
    case Cia402Command::kDisableVoltage:
      return 0x0000;
    case Cia402Command::kQuickStop:
      return 0x0002;
    case Cia402Command::kDisableOperation:
      return 0x0007;
    case Cia402Command::kFaultReset:
      return 0x0080;
    case Cia402Command::kNone:
      break;
  }
  return 0;
}

Cia402Command DecodeControlword(uint16_t cw) {
  // CiA 402-2 table 27, bit 7 excluded (fault reset acts on its edge)
  if ((cw & 0x02) == 0) {
    return Cia402Command::kDisableVoltage;
  }
  if ((cw & 0x06) == 0x02) {
    return Cia402Command::kQuickStop;
  }
  if ((cw & 0x07) == 0x06) {
    return Cia402Command::kShutdown;
  }
  if ((cw & 0x0F) == 0x07) {
    return Cia402Command::kSwitchOn;  // also "disable operation"
  }
  if ((cw & 0x0F) == 0x0F) {
    return Cia402Command::kEnableOperation;
  }
  return Cia402Command::kNone;
}

uint16_t ControlwordToward(Cia402State current, Cia402State target, uint16_t previous,
                           bool reset_faults) {
  using S = Cia402State;
  const uint16_t shutdown = ControlwordOf(Cia402Command::kShutdown);
  const uint16_t switch_on = ControlwordOf(Cia402Command::kSwitchOn);
  const uint16_t enable = ControlwordOf(Cia402Command::kEnableOperation);
  switch (current) {
    case S::kFault:
      if (!reset_faults) {
        return 0x0000;
      }
      return (previous & 0x80) != 0 ? 0x0000 : ControlwordOf(Cia402Command::kFaultReset);
    case S::kNotReadyToSwitchOn:
    case S::kFaultReactionActive:
    case S::kUnknown:
      return 0x0000;  // transient: wait for the drive
    default:
      break;
  }
  switch (target) {
    case S::kSwitchOnDisabled:
      return ControlwordOf(Cia402Command::kDisableVoltage);
    case S::kQuickStopActive:
      return ControlwordOf(Cia402Command::kQuickStop);
    case S::kReadyToSwitchOn:
      return shutdown;
    case S::kSwitchedOn:
      return current == S::kSwitchOnDisabled || current == S::kQuickStopActive ? shutdown
                                                                               : switch_on;
    case S::kOperationEnabled:
      switch (current) {
        case S::kSwitchOnDisabled:
          return shutdown;
        case S::kReadyToSwitchOn:
          return switch_on;
        default:
          return enable;  // switched on, enabled, quick stop active (transition 16)
      }
    default:
      return previous;
  }
}

Cia402State ApplyControlword(Cia402State s, uint16_t cw, uint16_t prev_cw, int16_t qs_option) {
  using S = Cia402State;
  using C = Cia402Command;
  if (s == S::kFault) {
    const bool edge = (cw & 0x80) != 0 && (prev_cw & 0x80) == 0;
    return edge ? S::kSwitchOnDisabled : s;  // 15
  }
  if (s == S::kNotReadyToSwitchOn || s == S::kFaultReactionActive) {
    return s;
  }
  const C c = DecodeControlword(cw);
  switch (s) {
    case S::kSwitchOnDisabled:
      return c == C::kShutdown ? S::kReadyToSwitchOn : s;  // 2
    case S::kReadyToSwitchOn:
      if (c == C::kSwitchOn) {
        return S::kSwitchedOn;  // 3
      }
      if (c == C::kEnableOperation) {
        return S::kOperationEnabled;  // 3 + 4
      }
      if (c == C::kDisableVoltage || c == C::kQuickStop) {
        return S::kSwitchOnDisabled;  // 7
      }
      return s;
    case S::kSwitchedOn:
      if (c == C::kEnableOperation) {
        return S::kOperationEnabled;  // 4
      }
      if (c == C::kShutdown) {
        return S::kReadyToSwitchOn;  // 6
      }
      if (c == C::kDisableVoltage || c == C::kQuickStop) {
        return S::kSwitchOnDisabled;  // 10
      }
      return s;
    case S::kOperationEnabled:
      if (c == C::kSwitchOn) {
        return S::kSwitchedOn;  // 5
      }
      if (c == C::kShutdown) {
        return S::kReadyToSwitchOn;  // 8
      }
      if (c == C::kDisableVoltage) {
        return S::kSwitchOnDisabled;  // 9
      }
      if (c == C::kQuickStop) {
        return S::kQuickStopActive;  // 11
      }
      return s;
    case S::kQuickStopActive:
      if (c == C::kDisableVoltage) {
        return S::kSwitchOnDisabled;  // 12
      }
      if (c == C::kEnableOperation && QuickStopStays(qs_option)) {
        return S::kOperationEnabled;  // 16
      }
      return s;
    default:
      return s;
  }
}

}  // namespace exo::hw
