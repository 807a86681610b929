#pragma once
// CANopen COB-IDs of the predefined connection set (CiA 301 §7.3.3): which function and node
// an 11-bit identifier belongs to, and the identifier of each service of a node.

#include <cstdint>

namespace exo::hw {

/// Node ids are 1..127; 0 addresses all nodes in NMT commands.
inline constexpr uint8_t kMaxNodeId = 127;

inline constexpr uint32_t kCobNmt = 0x000;
inline constexpr uint32_t kCobSync = 0x080;
inline constexpr uint32_t kCobTime = 0x100;

/// CANopen service of a COB-ID.
enum class CobFunction : uint8_t {
  kNmt,
  kSync,
  kEmcy,
  kTime,
  kTpdo,
  kRpdo,
  kSdoTx,
  kSdoRx,
  kHeartbeat,
  kUnknown
};

constexpr uint32_t EmcyCobId(uint8_t node) { return 0x080u + node; }
/// Transmit PDO `pdo` (0..3 = TPDO1..4) of `node`: sent by the node.
constexpr uint32_t TpdoCobId(int pdo, uint8_t node) { return 0x180u + 0x100u * pdo + node; }
/// Receive PDO `pdo` (0..3 = RPDO1..4) of `node`: received by the node.
constexpr uint32_t RpdoCobId(int pdo, uint8_t node) { return 0x200u + 0x100u * pdo + node; }
/// SDO server → client (response) of `node`.
constexpr uint32_t SdoTxCobId(uint8_t node) { return 0x580u + node; }
/// SDO client → server (request) to `node`.
constexpr uint32_t SdoRxCobId(uint8_t node) { return 0x600u + node; }
/// Heartbeat / boot-up of `node`.
constexpr uint32_t HeartbeatCobId(uint8_t node) { return 0x700u + node; }

/// Service, node and (for PDOs) PDO number 0..3 of an identifier.
struct CobInfo {
  CobFunction function = CobFunction::kUnknown;
  uint8_t node = 0;
  int pdo = -1;
};

/// Decodes a COB-ID of the predefined connection set.
constexpr CobInfo DecodeCobId(uint32_t id) {
  if (id > 0x7FF) {
    return {};
  }
  const uint32_t fn = id & 0x780u;
  const auto node = static_cast<uint8_t>(id & 0x7Fu);
  if (id == kCobNmt) {
    return {CobFunction::kNmt, 0, -1};
  }
  if (id == kCobSync) {
    return {CobFunction::kSync, 0, -1};
  }
  if (id == kCobTime) {
    return {CobFunction::kTime, 0, -1};
  }
  if (node == 0) {
    return {};
  }
  switch (fn) {
    case 0x080:
      return {CobFunction::kEmcy, node, -1};
    case 0x180:
    case 0x280:
    case 0x380:
    case 0x480:
      return {CobFunction::kTpdo, node, static_cast<int>((fn - 0x180u) / 0x100u)};
    case 0x200:
    case 0x300:
    case 0x400:
    case 0x500:
      return {CobFunction::kRpdo, node, static_cast<int>((fn - 0x200u) / 0x100u)};
    case 0x580:
      return {CobFunction::kSdoTx, node, -1};
    case 0x600:
      return {CobFunction::kSdoRx, node, -1};
    case 0x700:
      return {CobFunction::kHeartbeat, node, -1};
    default:
      return {};
  }
}

}  // namespace exo::hw
