#pragma once
// Checks every frame on the master's bus against the configuration and counts what does not
// belong there: unknown COB-IDs (no configured node or service), a length (DLC) other than the
// service or the PDO map prescribes, remote frames, undefined heartbeat states. It never sends
// and never changes what the master does with a frame; the master ignores such frames on its
// own (a short PDO or EMCY fails to decode, an unknown identifier is dropped). The counters
// make "malformed or unexpected frames are counted and ignored" observable (CanBackend turns a
// growing count into a session event).
//
// What it cannot see: extended (29-bit) or out-of-range identifiers, which CanBus drops before
// any participant (CANopen here is 11-bit only).
//
// Threads: OnFrame in the bus I/O thread; Stats() from any thread (atomics).

#include <array>
#include <atomic>
#include <cstdint>

#include "core/hw/can_frame.h"
#include "core/hw/drive_config.h"

namespace exo::hw {

/// What the audit found so far.
struct FrameAuditStats {
  uint64_t frames = 0;        ///< frames seen (received and sent by this bus's participants)
  uint64_t unknown_id = 0;    ///< no configured node/service uses this COB-ID
  uint64_t wrong_length = 0;  ///< DLC differs from the service's / PDO map's length
  uint64_t remote = 0;        ///< RTR frames (not used by this CANopen network)
  uint64_t bad_content = 0;   ///< e.g. a heartbeat with an undefined NMT state
  uint32_t last_id = 0;       ///< identifier of the last anomaly
  uint8_t last_len = 0;       ///< its DLC
  uint64_t Anomalies() const { return unknown_id + wrong_length + remote + bad_content; }
};

/// Why a frame is an anomaly (kNone: it fits the configuration).
enum class FrameVerdict : uint8_t { kNone, kUnknownId, kWrongLength, kRemote, kBadContent };

class FrameAudit final : public CanParticipant {
 public:
  explicit FrameAudit(const HwConfig& config);

  /// Pure check of one frame against the configuration (any thread).
  FrameVerdict Check(const CanFrame& frame) const;

  void OnStart(BusTime, CanFrameSink&) override {}
  void OnFrame(const CanFrame& frame, BusTime now, CanFrameSink& out) override;
  void Poll(BusTime, CanFrameSink&) override {}

  /// Any thread.
  FrameAuditStats Stats() const;

 private:
  enum class NodeKind : uint8_t { kNone, kDrive, kInsole, kCuff, kMaster };
  struct NodeInfo {
    NodeKind kind = NodeKind::kNone;
    int index = -1;  // drive: ExoJoint; sensor: index into config_.sensors
  };
  // expected payload length of TPDO/RPDO `pdo` of `node`, -1 if that PDO is not in use
  int PdoLength(const NodeInfo& node, int pdo, bool tpdo) const;

  HwConfig config_;
  std::array<NodeInfo, 128> nodes_{};
  std::atomic<uint64_t> frames_{0}, unknown_id_{0}, wrong_length_{0}, remote_{0}, bad_content_{0};
  std::atomic<uint32_t> last_id_{0};
  std::atomic<uint8_t> last_len_{0};
};

}  // namespace exo::hw
