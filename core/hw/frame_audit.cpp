#include "core/hw/frame_audit.h"

#include "core/hw/cob_id.h"
#include "core/hw/sensor_frames.h"

namespace exo::hw {

FrameAudit::FrameAudit(const HwConfig& config) : config_(config) {
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    nodes_[config_.drives[j].node_id] = {NodeKind::kDrive, static_cast<int>(j)};
  }
  for (std::size_t i = 0; i < config_.sensors.size(); ++i) {
    const SensorNodeConfig& s = config_.sensors[i];
    nodes_[s.node_id] = {s.kind == SensorKind::kInsole ? NodeKind::kInsole : NodeKind::kCuff,
                         static_cast<int>(i)};
  }
  nodes_[config_.bus.master_node_id & 0x7F] = {NodeKind::kMaster, -1};
}

int FrameAudit::PdoLength(const NodeInfo& node, int pdo, bool tpdo) const {
  switch (node.kind) {
    case NodeKind::kDrive: {
      const DriveProfile& p =
          config_.ProfileOf(config_.drives[static_cast<std::size_t>(node.index)]);
      const std::vector<PdoMap>& maps = tpdo ? p.tpdo : p.rpdo;
      if (pdo < 0 || pdo >= static_cast<int>(maps.size()) || maps[pdo].count == 0) {
        return -1;
      }
      return maps[pdo].Bytes();
    }
    case NodeKind::kInsole: {
      if (!tpdo || pdo > 1) {
        return -1;
      }
      const PdoMap m =
          InsolePdoMap(pdo, config_.sensors[static_cast<std::size_t>(node.index)].cells);
      return m.count == 0 ? -1 : m.Bytes();
    }
    case NodeKind::kCuff:
      return tpdo && pdo == 0 ? CuffPdoMap().Bytes() : -1;
    default:
      return -1;
  }
}

FrameVerdict FrameAudit::Check(const CanFrame& f) const {
  const CobInfo cob = DecodeCobId(f.id);
  const NodeInfo none;
  const NodeInfo& node = cob.node <= kMaxNodeId ? nodes_[cob.node] : none;
  const auto length = [&](bool ok) {
    return ok ? FrameVerdict::kNone : FrameVerdict::kWrongLength;
  };
  if (f.rtr) {
    return cob.function == CobFunction::kUnknown ? FrameVerdict::kUnknownId : FrameVerdict::kRemote;
  }
  switch (cob.function) {
    case CobFunction::kNmt:
      return length(f.len == 2);
    case CobFunction::kSync:
      return length(f.len <= 1);  // optional SYNC counter
    case CobFunction::kEmcy:
      if (node.kind == NodeKind::kNone || node.kind == NodeKind::kMaster) {
        return FrameVerdict::kUnknownId;
      }
      return length(f.len == 8);
    case CobFunction::kTpdo:
    case CobFunction::kRpdo: {
      const int expected = PdoLength(node, cob.pdo, cob.function == CobFunction::kTpdo);
      if (expected < 0) {
        return FrameVerdict::kUnknownId;
      }
      return length(f.len == expected);
    }
    case CobFunction::kSdoTx:
    case CobFunction::kSdoRx:
      if (node.kind == NodeKind::kNone || node.kind == NodeKind::kMaster) {
        return FrameVerdict::kUnknownId;
      }
      return length(f.len == 8);
    case CobFunction::kHeartbeat: {
      if (node.kind == NodeKind::kNone) {
        return FrameVerdict::kUnknownId;
      }
      if (f.len != 1) {
        return FrameVerdict::kWrongLength;
      }
      const uint8_t s = f.data[0] & 0x7F;  // bit 7: toggle bit of node guarding
      const bool defined = s == 0x00 || s == 0x04 || s == 0x05 || s == 0x7F;
      return defined ? FrameVerdict::kNone : FrameVerdict::kBadContent;
    }
    case CobFunction::kTime:  // no TIME producer on this network
    case CobFunction::kUnknown:
      return FrameVerdict::kUnknownId;
  }
  return FrameVerdict::kUnknownId;
}

void FrameAudit::OnFrame(const CanFrame& frame, BusTime /*now*/, CanFrameSink& /*out*/) {
  frames_.fetch_add(1, std::memory_order_relaxed);
  const FrameVerdict v = Check(frame);
  if (v == FrameVerdict::kNone) {
    return;
  }
  switch (v) {
    case FrameVerdict::kUnknownId:
      unknown_id_.fetch_add(1, std::memory_order_relaxed);
      break;
    case FrameVerdict::kWrongLength:
      wrong_length_.fetch_add(1, std::memory_order_relaxed);
      break;
    case FrameVerdict::kRemote:
      remote_.fetch_add(1, std::memory_order_relaxed);
      break;
    case FrameVerdict::kBadContent:
      bad_content_.fetch_add(1, std::memory_order_relaxed);
      break;
    case FrameVerdict::kNone:
      break;
  }
  last_id_.store(frame.id, std::memory_order_relaxed);
  last_len_.store(frame.len, std::memory_order_relaxed);
}

FrameAuditStats FrameAudit::Stats() const {
  FrameAuditStats s;
  s.frames = frames_.load(std::memory_order_relaxed);
  s.unknown_id = unknown_id_.load(std::memory_order_relaxed);
  s.wrong_length = wrong_length_.load(std::memory_order_relaxed);
  s.remote = remote_.load(std::memory_order_relaxed);
  s.bad_content = bad_content_.load(std::memory_order_relaxed);
  s.last_id = last_id_.load(std::memory_order_relaxed);
  s.last_len = last_len_.load(std::memory_order_relaxed);
  return s;
}

}  // namespace exo::hw
