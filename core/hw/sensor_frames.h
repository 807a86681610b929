#pragma once
// Frame layout of the sensor nodes (documented in core/hw/README.md). Both kinds are CANopen
// slaves with fixed TPDO maps, sent synchronously on every SYNC (transmission type 1):
//
//  insole (node 0x20 right foot, 0x21 left foot), object 0x2100 sub 1..8: cell pressure,
//    u16, 0.1 kPa per bit (0..6553.5 kPa). TPDO1 (0x180 + node): cells 1..4;
//    TPDO2 (0x280 + node): cells 5..N (N = 4..8; absent when N = 4).
//  cuff (0x22 right thigh, 0x23 left thigh, 0x24 right shank, 0x25 left shank), object 0x2110:
//    TPDO1 (0x180 + node), 8 bytes: fx, fy, fz as i16, 0.1 N per bit (+-3276.7 N), in the
//    segment's joint frame (DESIGN.md "Interaction force"); byte 6 sequence counter (u8,
//    +1 per frame); byte 7 status bits (CuffStatusBits).

#include <array>
#include <cstdint>
#include <optional>

#include "core/hw/can_frame.h"
#include "core/hw/pdo_mapping.h"

namespace exo::hw {

inline constexpr uint16_t kObjInsolePressure = 0x2100;
inline constexpr uint16_t kObjCuffForce = 0x2110;
inline constexpr double kPressureLsbKpa = 0.1;
inline constexpr double kForceLsbN = 0.1;
inline constexpr int kMaxInsoleCells = 8;

enum CuffStatusBits : uint8_t { kCuffOverload = 1u << 0, kCuffSensorFault = 1u << 1 };

/// Pressures of one insole.
struct InsoleReading {
  int cells = 0;
  std::array<double, kMaxInsoleCells> pressure_kpa{};
};

/// Force of one cuff sensor.
struct CuffReading {
  std::array<double, 3> force_n{};  ///< x, y, z in the segment's joint frame
  uint8_t sequence = 0;
  uint8_t status = 0;  ///< CuffStatusBits
};

/// kPa -> raw, saturated to 0..65535.
uint16_t PressureToRaw(double kpa);
/// N -> raw, saturated to +-32767.
int16_t ForceToRaw(double n);

/// TPDO map `pdo` (0 or 1) of an insole with `cells` cells; count 0 if that PDO is unused.
PdoMap InsolePdoMap(int pdo, int cells);
/// TPDO1 map of a cuff sensor.
PdoMap CuffPdoMap();

/// Decodes insole TPDO `pdo` into the cells it carries; false if the frame is too short.
bool DecodeInsolePdo(int pdo, const CanFrame& frame, InsoleReading& into);
/// Decodes a cuff TPDO1; nullopt if the frame is too short.
std::optional<CuffReading> DecodeCuffPdo(const CanFrame& frame);

}  // namespace exo::hw
