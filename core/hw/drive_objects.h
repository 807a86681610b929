#pragma once
// The CiA 402 objects this project uses on its drives, with their sizes and PDO direction:
// one table shared by the configuration loader (which objects a profile may map), the
// master (how to fill RPDOs and read TPDOs) and the drive simulator (its dictionary).

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace exo::hw {

inline constexpr uint16_t kObjAbortConnection = 0x6007;     ///< i16 abort connection option
inline constexpr uint16_t kObjErrorCode = 0x603F;           ///< u16 last error code
inline constexpr uint16_t kObjControlword = 0x6040;         ///< u16
inline constexpr uint16_t kObjStatusword = 0x6041;          ///< u16
inline constexpr uint16_t kObjQuickStopOption = 0x605A;     ///< i16
inline constexpr uint16_t kObjModeOfOperation = 0x6060;     ///< i8
inline constexpr uint16_t kObjModeDisplay = 0x6061;         ///< i8
inline constexpr uint16_t kObjPositionActual = 0x6064;      ///< i32 counts
inline constexpr uint16_t kObjVelocityActual = 0x606C;      ///< i32 counts/s
inline constexpr uint16_t kObjTargetTorque = 0x6071;        ///< i16 per mille
inline constexpr uint16_t kObjTorqueActual = 0x6077;        ///< i16 per mille of rated torque
inline constexpr uint16_t kObjTargetPosition = 0x607A;      ///< i32 counts
inline constexpr uint16_t kObjSoftwareLimits = 0x607D;      ///< sub 1 min, sub 2 max, i32 counts
inline constexpr uint16_t kObjMaxProfileVelocity = 0x607F;  ///< u32 counts/s
inline constexpr uint16_t kObjQuickStopDecel = 0x6085;      ///< u32 counts/s^2
inline constexpr uint16_t kObjVelocityOffset = 0x60B1;      ///< i32 counts/s (CSP feed-forward)
inline constexpr uint16_t kObjTorqueOffset = 0x60B2;        ///< i16 per mille
inline constexpr uint16_t kObjMaxAcceleration = 0x60C5;     ///< u32 counts/s^2
inline constexpr uint16_t kObjFollowingError = 0x60F4;      ///< i32 counts
inline constexpr uint16_t kObjTargetVelocity = 0x60FF;      ///< i32 counts/s

/// Mode of operation 0x6060: cyclic synchronous position.
inline constexpr int8_t kModeCyclicSyncPosition = 8;
/// CiA 402 device type 0x1000 of a servo drive (profile 402, servo drive bit).
inline constexpr uint32_t kDeviceTypeServo = 0x00020192;

/// A PDO-mappable drive object.
struct DriveObject {
  uint16_t index;
  uint8_t subindex;
  uint8_t bits;
  bool is_signed;
  bool receive;  ///< true: master -> drive (RPDO); false: drive -> master (TPDO)
  std::string_view name;
};

inline constexpr DriveObject kDriveObjects[] = {
    {kObjControlword, 0, 16, false, true, "0x6040 controlword"},
    {kObjTargetPosition, 0, 32, true, true, "0x607A target position"},
    {kObjTargetVelocity, 0, 32, true, true, "0x60FF target velocity"},
    {kObjVelocityOffset, 0, 32, true, true, "0x60B1 velocity offset"},
    {kObjTorqueOffset, 0, 16, true, true, "0x60B2 torque offset"},
    {kObjStatusword, 0, 16, false, false, "0x6041 statusword"},
    {kObjPositionActual, 0, 32, true, false, "0x6064 position actual"},
    {kObjVelocityActual, 0, 32, true, false, "0x606C velocity actual"},
    {kObjTorqueActual, 0, 16, true, false, "0x6077 torque actual"},
    {kObjErrorCode, 0, 16, false, false, "0x603F error code"},
    {kObjModeDisplay, 0, 8, true, false, "0x6061 mode display"},
    {kObjFollowingError, 0, 32, true, false, "0x60F4 following error"},
};

/// The entry for index:sub, or nullptr.
constexpr const DriveObject* FindDriveObject(uint16_t index, uint8_t sub) {
  for (const DriveObject& o : kDriveObjects) {
    if (o.index == index && o.subindex == sub) {
      return &o;
    }
  }
  return nullptr;
}

/// "0x6040:00/16, 0x607A:00/32, ..." of the RPDO (receive) or TPDO objects.
inline std::string DriveObjectList(bool receive) {
  std::string out;
  for (const DriveObject& o : kDriveObjects) {
    if (o.receive != receive) {
      continue;
    }
    char buf[24];
    std::snprintf(buf, sizeof buf, "%s0x%04X:%02X/%u", out.empty() ? "" : ", ", unsigned{o.index},
                  unsigned{o.subindex}, unsigned{o.bits});
    out += buf;
  }
  return out;
}

}  // namespace exo::hw
