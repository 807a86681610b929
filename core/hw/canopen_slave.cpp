#include "core/hw/canopen_slave.h"

#include <chrono>

#include "core/hw/cob_id.h"
#include "core/hw/emcy.h"
#include "core/hw/sdo_abort.h"

namespace exo::hw {
namespace {

constexpr uint32_t kCobInvalid = 0x80000000u;
constexpr uint16_t kRpdoComm = 0x1400, kRpdoMap = 0x1600, kTpdoComm = 0x1800, kTpdoMap = 0x1A00;

bool IsSyncType(int64_t type) { return type >= 0 && type <= 240; }

}  // namespace

void CanOpenSlave::AddCommunicationObjects(ObjectDictionary& od, const SlaveIdentity& id) {
  using T = OdType;
  using A = OdAccess;
  od.AddNumber(0x1000, 0, T::kU32, A::kConst, id.device_type);
  od.AddNumber(0x1001, 0, T::kU8, A::kReadOnly, 0, true);
  od.AddString(0x1008, 0, A::kConst, id.device_name);
  od.AddString(0x100A, 0, A::kConst, id.software_version);
  od.AddNumber(0x1016, 0, T::kU8, A::kConst, 1);
  od.AddNumber(0x1016, 1, T::kU32, A::kReadWrite, 0);  // node << 16 | time ms
  od.AddNumber(0x1017, 0, T::kU16, A::kReadWrite, 0);  // producer heartbeat time ms
  od.AddNumber(0x1018, 0, T::kU8, A::kConst, 2);
  od.AddNumber(0x1018, 1, T::kU32, A::kReadOnly, id.vendor_id);
  od.AddNumber(0x1018, 2, T::kU32, A::kReadOnly, id.product_code);
  for (int p = 0; p < 4; ++p) {
    const auto pi = static_cast<uint16_t>(p);
    for (const bool rx : {true, false}) {
      const std::vector<PdoMap>& defaults = rx ? id.default_rpdo : id.default_tpdo;
      const bool used = p < static_cast<int>(defaults.size()) && defaults[p].count > 0;
      const uint32_t cob = rx ? RpdoCobId(p, id.node_id) : TpdoCobId(p, id.node_id);
      const uint16_t comm = (rx ? kRpdoComm : kTpdoComm) + pi;
      const uint16_t map = (rx ? kRpdoMap : kTpdoMap) + pi;
      od.AddNumber(comm, 0, T::kU8, A::kConst, 2);
      od.AddNumber(comm, 1, T::kU32, A::kReadWrite, used ? cob : (cob | kCobInvalid));
      od.AddNumber(comm, 2, T::kU8, A::kReadWrite, rx ? 255 : 1);  // RPDO async, TPDO every SYNC
      od.AddNumber(map, 0, T::kU8, A::kReadWrite, used ? defaults[p].count : 0, false, 0, 8);
      for (int e = 0; e < PdoMap::kMaxEntries; ++e) {
        const uint32_t v =
            used && e < defaults[p].count ? EncodeMappingEntry(defaults[p].entries[e]) : 0;
        od.AddNumber(map, static_cast<uint8_t>(e + 1), T::kU32, A::kReadWrite, v);
      }
    }
  }
}

CanOpenSlave::CanOpenSlave(uint8_t node_id, ObjectDictionary& od)
    : node_(node_id), od_(od), sdo_(node_id, od) {
  od_.SetWriteCheck([this](const OdEntry& e, int64_t v) { return CheckWrite(e, v); });
}

uint32_t CanOpenSlave::CheckWrite(const OdEntry& e, int64_t v) const {
  const bool rx_comm = e.index >= kRpdoComm && e.index < kRpdoComm + 4;
  const bool tx_comm = e.index >= kTpdoComm && e.index < kTpdoComm + 4;
  const bool rx_map = e.index >= kRpdoMap && e.index < kRpdoMap + 4;
  const bool tx_map = e.index >= kTpdoMap && e.index < kTpdoMap + 4;
  if (rx_comm || tx_comm) {
    const int64_t cob = od_.Get(e.index, 1);
    const bool valid_now = (cob & kCobInvalid) == 0;
    if (e.subindex == 1) {
      if ((v & 0x1FFFF800) != 0) {
        return sdo::kAbortValueRange;  // 29-bit ids not supported
      }
      // CiA 301: a valid PDO's COB-ID may only be made invalid, not changed
      if (valid_now && (v & kCobInvalid) == 0 && (v & 0x7FF) != (cob & 0x7FF)) {
        return sdo::kAbortValueRange;
      }
    } else if (e.subindex == 2) {
      if (tx_comm ? !(v >= 1 && v <= 240) : !(IsSyncType(v) || v == 254 || v == 255)) {
        return sdo::kAbortValueRange;
      }
    }
    return 0;
  }
  if (!rx_map && !tx_map) {
    return 0;
  }
  const uint16_t comm = static_cast<uint16_t>(e.index - (rx_map ? kRpdoMap : kTpdoMap) +
                                              (rx_map ? kRpdoComm : kTpdoComm));
  if ((od_.Get(comm, 1) & kCobInvalid) == 0) {
    return sdo::kAbortDeviceState;  // PDO still valid
  }
  if (e.subindex == 0) {
    int bits = 0;
    for (int i = 1; i <= v; ++i) {
      const PdoEntry m = DecodeMappingEntry(static_cast<uint32_t>(od_.Get(e.index, i)));
      bits += m.bits;
    }
    return bits > 64 ? sdo::kAbortPdoLength : 0;
  }
  if (od_.Get(e.index, 0) != 0) {
    return sdo::kAbortDeviceState;  // sub 0 must be 0 first
  }
  const PdoEntry m = DecodeMappingEntry(static_cast<uint32_t>(v));
  const OdEntry* target = od_.Find(m.index, m.subindex);
  if (target == nullptr) {
    return sdo::kAbortNoObject;
  }
  if (!target->pdo_mappable || OdTypeSize(target->type) * 8 != m.bits) {
    return sdo::kAbortNotMappable;
  }
  const bool readable = target->access != OdAccess::kWriteOnly;
  const bool writable =
      target->access == OdAccess::kReadWrite || target->access == OdAccess::kWriteOnly;
  if (rx_map ? !writable : !readable) {
    return sdo::kAbortNotMappable;
  }
  return 0;
}

PdoMap CanOpenSlave::MapOf(uint16_t mapping_index) const {
  PdoMap map;
  const int64_t n = od_.Get(mapping_index, 0);
  for (int i = 1; i <= n && i <= PdoMap::kMaxEntries; ++i) {
    map.Add(DecodeMappingEntry(static_cast<uint32_t>(od_.Get(mapping_index, i))));
  }
  return map;
}

void CanOpenSlave::Emit(const CanFrame& f, CanFrameSink& out) {
  if (!silent_) {
    out.Send(f);
  }
}

void CanOpenSlave::Boot(BusTime now, CanFrameSink& out) {
  pending_ = {};
  sync_counter_ = {};
  consumer_armed_ = false;
  consumer_lost_ = false;
  nmt_ = NmtState::kPreOperational;
  Emit(HeartbeatFrame(node_, NmtState::kBootUp), out);
  heartbeat_ms_ = od_.Get(0x1017, 0);
  consumer_param_ = od_.Get(0x1016, 1);
  next_heartbeat_ = now + std::chrono::milliseconds(heartbeat_ms_);
}

void CanOpenSlave::Start(BusTime now, CanFrameSink& out) { Boot(now, out); }

void CanOpenSlave::ApplyRpdo(int pdo, const PendingRpdo& values) {
  const PdoMap map = MapOf(static_cast<uint16_t>(kRpdoMap + pdo));
  for (int i = 0; i < map.count; ++i) {
    od_.Set(map.entries[i].index, map.entries[i].subindex, values.values[i]);
  }
}

SlaveFrameEffect CanOpenSlave::OnFrame(const CanFrame& f, BusTime now, CanFrameSink& out) {
  SlaveFrameEffect effect;
  if (silent_) {
    return effect;
  }
  if (const auto nmt = DecodeNmt(f)) {
    if (!Addresses(*nmt, node_)) {
      return effect;
    }
    switch (nmt->command) {
      case NmtCommand::kStart:
        nmt_ = NmtState::kOperational;
        break;
      case NmtCommand::kStop:
        nmt_ = NmtState::kStopped;
        break;
      case NmtCommand::kEnterPreOperational:
        nmt_ = NmtState::kPreOperational;
        break;
      case NmtCommand::kResetNode:
        od_.RestoreDefaults(0x0000, 0xFFFF);
        effect.reset_application = true;
        Boot(now, out);
        break;
      case NmtCommand::kResetCommunication:
        od_.RestoreDefaults(0x1000, 0x1FFF);
        Boot(now, out);
        break;
    }
    return effect;
  }
  const CobInfo cob = DecodeCobId(f.id);
  if (cob.function == CobFunction::kHeartbeat) {
    const auto monitored = static_cast<uint8_t>((consumer_param_ >> 16) & 0x7F);
    const int64_t ms = consumer_param_ & 0xFFFF;
    if (cob.node == monitored && ms != 0 && DecodeHeartbeat(f)) {
      consumer_armed_ = true;
      consumer_lost_ = false;
      consumer_deadline_ = now + std::chrono::milliseconds(ms);
    }
    return effect;
  }
  if (nmt_ == NmtState::kStopped) {
    return effect;
  }
  if (cob.function == CobFunction::kSdoRx && cob.node == node_) {
    const uint64_t writes = od_.write_count();
    if (auto reply = sdo_.OnRequest(f, now)) {
      Emit(*reply, out);
    }
    if (od_.write_count() != writes) {
      // a changed heartbeat parameter takes effect at once
      if (od_.Get(0x1017, 0) != heartbeat_ms_) {
        heartbeat_ms_ = od_.Get(0x1017, 0);
        next_heartbeat_ = now + std::chrono::milliseconds(heartbeat_ms_);
      }
      if (od_.Get(0x1016, 1) != consumer_param_) {
        consumer_param_ = od_.Get(0x1016, 1);
        consumer_armed_ = false;
        consumer_lost_ = false;
      }
    }
    return effect;
  }
  if (nmt_ != NmtState::kOperational) {
    return effect;
  }
  if (f.id == kCobSync && f.len <= 1) {
    for (int p = 0; p < 4; ++p) {
      if (pending_[p].valid) {
        ApplyRpdo(p, pending_[p]);
        pending_[p].valid = false;
        effect.rpdo_applied = true;
      }
    }
    effect.sync = true;
    return effect;
  }
  for (int p = 0; p < 4; ++p) {
    const int64_t cob_id = od_.Get(static_cast<uint16_t>(kRpdoComm + p), 1);
    if ((cob_id & kCobInvalid) != 0 || (cob_id & 0x7FF) != static_cast<int64_t>(f.id)) {
      continue;
    }
    const PdoMap map = MapOf(static_cast<uint16_t>(kRpdoMap + p));
    std::array<uint64_t, PdoMap::kMaxEntries> raw{};
    if (!UnpackPdo(map, f.data.data(), f.len, raw.data())) {
      SendEmcy(0x8210, kErrCommunication, out);  // PDO not processed due to length error
      return effect;
    }
    PendingRpdo values;
    values.valid = true;
    for (int i = 0; i < map.count; ++i) {
      values.values[i] = SignExtend(raw[i], map.entries[i].bits);
    }
    if (IsSyncType(od_.Get(static_cast<uint16_t>(kRpdoComm + p), 2))) {
      pending_[p] = values;  // applied at the next SYNC
    } else {
      ApplyRpdo(p, values);
      effect.rpdo_applied = true;
    }
    return effect;
  }
  return effect;
}

void CanOpenSlave::SendSyncTpdos(CanFrameSink& out) {
  if (nmt_ != NmtState::kOperational) {
    return;
  }
  for (int p = 0; p < 4; ++p) {
    const auto comm = static_cast<uint16_t>(kTpdoComm + p);
    const int64_t cob_id = od_.Get(comm, 1);
    if ((cob_id & kCobInvalid) != 0) {
      continue;
    }
    const int64_t type = od_.Get(comm, 2);
    if (type < 1 || type > 240 || ++sync_counter_[p] < type) {
      continue;
    }
    sync_counter_[p] = 0;
    const PdoMap map = MapOf(static_cast<uint16_t>(kTpdoMap + p));
    if (map.count == 0) {
      continue;
    }
    std::array<int64_t, PdoMap::kMaxEntries> values{};
    for (int i = 0; i < map.count; ++i) {
      values[i] = od_.Get(map.entries[i].index, map.entries[i].subindex);
    }
    CanFrame f;
    f.id = static_cast<uint32_t>(cob_id & 0x7FF);
    f.len = PackPdo(map, values.data(), f.data.data());
    Emit(f, out);
  }
}

void CanOpenSlave::Poll(BusTime now, CanFrameSink& out) {
  if (heartbeat_ms_ > 0 && now >= next_heartbeat_) {
    next_heartbeat_ += std::chrono::milliseconds(heartbeat_ms_);
    if (next_heartbeat_ < now) {
      next_heartbeat_ = now + std::chrono::milliseconds(heartbeat_ms_);
    }
    if (!heartbeat_muted_) {
      Emit(HeartbeatFrame(node_, nmt_), out);
    }
  }
  if (consumer_armed_ && now >= consumer_deadline_) {
    consumer_armed_ = false;  // re-armed by the next heartbeat
    consumer_lost_ = true;
    consumer_timeout_event_ = true;
    SendEmcy(kEmcyHeartbeat, kErrCommunication, out);
    if (nmt_ == NmtState::kOperational) {
      nmt_ = NmtState::kPreOperational;  // 0x1029:1 = 0
    }
  }
  if (auto abort = sdo_.CheckTimeout(now)) {
    Emit(*abort, out);
  }
}

void CanOpenSlave::SendEmcy(uint16_t error_code, uint8_t error_register, CanFrameSink& out) {
  const uint8_t reg = error_code == kEmcyNoError ? 0 : (error_register | kErrGeneric);
  od_.Set(0x1001, 0, reg);
  Emit(EncodeEmcy(node_, error_code, reg), out);
}

bool CanOpenSlave::TakeConsumerTimeout() {
  const bool e = consumer_timeout_event_;
  consumer_timeout_event_ = false;
  return e;
}

}  // namespace exo::hw
