#pragma once
// Emergency messages (CiA 301 §7.2.7): error code, error register (0x1001) and five
// manufacturer bytes, with the error-code classes of CiA 301 and the drive codes of CiA 402.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/hw/can_frame.h"

namespace exo::hw {

/// Error register bits (object 0x1001).
enum ErrorRegisterBits : uint8_t {
  kErrGeneric = 1u << 0,
  kErrCurrent = 1u << 1,
  kErrVoltage = 1u << 2,
  kErrTemperature = 1u << 3,
  kErrCommunication = 1u << 4,
  kErrDeviceProfile = 1u << 5,
  kErrManufacturer = 1u << 7,
};

/// Frequently used error codes.
inline constexpr uint16_t kEmcyNoError = 0x0000;
inline constexpr uint16_t kEmcyOverCurrent = 0x2310;
inline constexpr uint16_t kEmcyDriveTemperature = 0x4310;
inline constexpr uint16_t kEmcyHeartbeat = 0x8130;
inline constexpr uint16_t kEmcyRecoveredBusOff = 0x8140;
inline constexpr uint16_t kEmcyFollowingError = 0x8611;

/// One decoded emergency message.
struct EmcyMessage {
  uint8_t node = 0;
  uint16_t error_code = 0;
  uint8_t error_register = 0;
  std::array<uint8_t, 5> manufacturer{};
};

/// EMCY frame of `node` (COB-ID 0x80 + node, 8 bytes).
CanFrame EncodeEmcy(uint8_t node, uint16_t error_code, uint8_t error_register,
                    const std::array<uint8_t, 5>& manufacturer = {});
/// Decodes an EMCY frame; nullopt if `f` is not one (wrong COB-ID or fewer than 3 bytes).
std::optional<EmcyMessage> DecodeEmcy(const CanFrame& f);

/// Class of an error code per CiA 301 ("Current, device output side", "Monitoring" ...).
std::string_view EmcyCodeClass(uint16_t code);
/// Specific text of a known code (CiA 301/402), else its class.
std::string_view EmcyCodeText(uint16_t code);
/// Names of the set bits of an error register, "generic, current"; "none" if 0.
std::string ErrorRegisterText(uint8_t error_register);
/// "node 2 EMCY 0x2310 Continuous over-current (register: generic, current)".
std::string DescribeEmcy(const EmcyMessage& m);

}  // namespace exo::hw
