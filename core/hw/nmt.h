#pragma once
// NMT commands and node states, and the heartbeat / boot-up message (CiA 301 §7.2.8.3).

#include <cstdint>
#include <optional>
#include <string_view>

#include "core/hw/can_frame.h"
#include "core/hw/cob_id.h"

namespace exo::hw {

/// NMT command specifier (byte 0 of the NMT frame, COB-ID 0x000).
enum class NmtCommand : uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};

/// NMT state as carried by heartbeat messages (0x700 + node).
enum class NmtState : uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};

/// "boot-up", "stopped", "operational", "pre-operational".
constexpr std::string_view NmtStateName(NmtState s) {
  switch (s) {
    case NmtState::kBootUp:
      return "boot-up";
    case NmtState::kStopped:
      return "stopped";
    case NmtState::kOperational:
      return "operational";
    case NmtState::kPreOperational:
      return "pre-operational";
  }
  return "unknown";
}

/// NMT command frame for `node` (0 = all nodes).
inline CanFrame NmtFrame(NmtCommand command, uint8_t node) {
  return CanFrame::Make(kCobNmt, {static_cast<uint8_t>(command), node});
}

/// A decoded NMT command.
struct NmtRequest {
  NmtCommand command;
  uint8_t node;  ///< 0 = all nodes
};

/// Decodes an NMT frame; nullopt if `f` is not a well-formed NMT command.
inline std::optional<NmtRequest> DecodeNmt(const CanFrame& f) {
  if (f.id != kCobNmt || f.len != 2 || f.rtr) {
    return std::nullopt;
  }
  switch (f.data[0]) {
    case 0x01:
    case 0x02:
    case 0x80:
    case 0x81:
    case 0x82:
      return NmtRequest{static_cast<NmtCommand>(f.data[0]), f.data[1]};
    default:
      return std::nullopt;
  }
}

/// True if the request addresses `node` (directly or as a broadcast).
constexpr bool Addresses(const NmtRequest& r, uint8_t node) {
  return r.node == 0 || r.node == node;
}

/// Heartbeat (or, with kBootUp, boot-up) message of `node`.
inline CanFrame HeartbeatFrame(uint8_t node, NmtState state) {
  return CanFrame::Make(HeartbeatCobId(node), {static_cast<uint8_t>(state)});
}

/// Decodes a heartbeat / boot-up message; nullopt if `f` is not one.
inline std::optional<NmtState> DecodeHeartbeat(const CanFrame& f) {
  if (DecodeCobId(f.id).function != CobFunction::kHeartbeat || f.len != 1 || f.rtr) {
    return std::nullopt;
  }
  switch (f.data[0] & 0x7F) {  // bit 7 is the node-guarding toggle, 0 in heartbeats
    case 0x00:
      return NmtState::kBootUp;
    case 0x04:
      return NmtState::kStopped;
    case 0x05:
      return NmtState::kOperational;
    case 0x7F:
      return NmtState::kPreOperational;
    default:
      return std::nullopt;
  }
}

/// SYNC frame (no counter).
inline CanFrame SyncFrame() { return CanFrame::Make(kCobSync, {}); }

}  // namespace exo::hw
