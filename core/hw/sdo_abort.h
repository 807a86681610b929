#pragma once
// SDO abort codes (CiA 301 §7.2.4.3.17) and their messages.

#include <cstdint>
#include <string>
#include <string_view>

namespace exo::hw::sdo {

inline constexpr uint32_t kAbortToggleBit = 0x05030000;
inline constexpr uint32_t kAbortTimeout = 0x05040000;
inline constexpr uint32_t kAbortCommand = 0x05040001;
inline constexpr uint32_t kAbortOutOfMemory = 0x05040005;
inline constexpr uint32_t kAbortUnsupportedAccess = 0x06010000;
inline constexpr uint32_t kAbortWriteOnly = 0x06010001;
inline constexpr uint32_t kAbortReadOnly = 0x06010002;
inline constexpr uint32_t kAbortNoObject = 0x06020000;
inline constexpr uint32_t kAbortNotMappable = 0x06040041;
inline constexpr uint32_t kAbortPdoLength = 0x06040042;
inline constexpr uint32_t kAbortParameterIncompatible = 0x06040043;
inline constexpr uint32_t kAbortHardware = 0x06060000;
inline constexpr uint32_t kAbortLengthMismatch = 0x06070010;
inline constexpr uint32_t kAbortLengthTooHigh = 0x06070012;
inline constexpr uint32_t kAbortLengthTooLow = 0x06070013;
inline constexpr uint32_t kAbortNoSubindex = 0x06090011;
inline constexpr uint32_t kAbortValueRange = 0x06090030;
inline constexpr uint32_t kAbortValueTooHigh = 0x06090031;
inline constexpr uint32_t kAbortValueTooLow = 0x06090032;
inline constexpr uint32_t kAbortGeneral = 0x08000000;
inline constexpr uint32_t kAbortCannotStore = 0x08000020;
inline constexpr uint32_t kAbortDeviceState = 0x08000022;

/// CiA 301 text of an abort code ("Object does not exist in the object dictionary");
/// "Unknown abort code" for codes outside the table.
std::string_view AbortCodeText(uint32_t code);

/// "0x06020000 Object does not exist in the object dictionary".
std::string DescribeAbort(uint32_t code);

}  // namespace exo::hw::sdo
