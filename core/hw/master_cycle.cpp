// CanOpenMaster's cyclic part (bus I/O thread): SYNC, controlword and targets into the RPDOs,
// actuals out of the TPDOs, sensor frames, and the snapshot for the control loop.

#include <algorithm>

#include "core/hw/canopen_master.h"
#include "core/hw/cob_id.h"
#include "core/hw/drive_objects.h"
#include "core/hw/nmt.h"

namespace exo::hw {

Cia402State CanOpenMaster::TargetStateOf(const DriveRuntime& d) const {
  switch (phase_.load()) {
    case MasterPhase::kEnabling:
    case MasterPhase::kOperational:
      return d.dropped ? Cia402State::kSwitchOnDisabled : Cia402State::kOperationEnabled;
    case MasterPhase::kQuickStop:
      return Cia402State::kQuickStopActive;
    default:
      return Cia402State::kSwitchOnDisabled;
  }
}

void CanOpenMaster::UpdateDriveState(DriveRuntime& d, uint16_t statusword) {
  d.statusword = statusword;
  const Cia402State next = DecodeStatusword(statusword);
  if (next == d.state) {
    return;
  }
  const Cia402State before = d.state;
  d.state = next;
  dirty_ = true;
  if (next == Cia402State::kOperationEnabled) {
    d.reached = true;
  }
  if (next == Cia402State::kFault || next == Cia402State::kFaultReactionActive) {
    if (before != Cia402State::kFaultReactionActive) {
      Event(EventType::kFault, d.error_code, d.slave->node, "%s: %s", d.slave->label.c_str(),
            std::string(Cia402StateName(next)).c_str());
    }
  }
  if (d.state != Cia402State::kFault) {
    d.reset_fault = false;
  }
  const MasterPhase p = phase_.load();
  if (before == Cia402State::kOperationEnabled && d.reached && !d.dropped &&
      (p == MasterPhase::kOperational || p == MasterPhase::kEnabling)) {
    d.dropped = true;  // not re-enabled without RequestEnable
    Event(EventType::kFault, d.error_code, d.slave->node,
          "%s dropped out of Operation enabled (%s)", d.slave->label.c_str(),
          std::string(Cia402StateName(next)).c_str());
  }
}

void CanOpenMaster::RunCycle(BusTime /*now*/, CanFrameSink& out) {
  out.Send(SyncFrame());
  ++sync_count_;
  Command cmd;
  {
    std::lock_guard lock(command_mutex_);
    cmd = command_;
  }
  const bool running = phase_ == MasterPhase::kOperational;
  const bool fresh = cmd.seq != last_command_seq_;
  last_command_seq_ = cmd.seq;
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    DriveRuntime& d = drives_[j];
    if (!d.slave->present) {
      continue;
    }
    d.controlword = ControlwordToward(d.state, TargetStateOf(d), d.controlword, d.reset_fault);
    const bool enabled = d.state == Cia402State::kOperationEnabled;
    d.target_velocity = 0;
    if (!enabled) {
      d.target = d.position;  // CSP: enable without a jump
    } else if (running && !d.dropped && cmd.seq > seq_at_enable_) {
      const JointDriveConfig& c = *d.cfg;
      const double q = std::clamp(cmd.q[j], c.position_min_rad, c.position_max_rad);
      d.clamped = q != cmd.q[j];
      d.target = c.PositionToCounts(q);
      // a command not renewed since the last SYNC holds its position without feed-forward
      if (fresh) {
        d.target_velocity = c.VelocityToCounts(
            std::clamp(cmd.qd[j], -c.velocity_limit_rad_s, c.velocity_limit_rad_s));
      }
    }  // else: hold the last target
    for (std::size_t p = 0; p < d.profile->rpdo.size(); ++p) {
      const PdoMap& map = d.profile->rpdo[p];
      std::array<int64_t, PdoMap::kMaxEntries> values{};
      for (int i = 0; i < map.count; ++i) {
        switch (map.entries[i].index) {
          case kObjControlword:
            values[i] = d.controlword;
            break;
          case kObjTargetPosition:
            values[i] = d.target;
            break;
          case kObjTargetVelocity:
          case kObjVelocityOffset:
            values[i] = d.target_velocity;
            break;
          default:
            values[i] = 0;
            break;
        }
      }
      CanFrame f;
      f.id = RpdoCobId(static_cast<int>(p), d.slave->node);
      f.len = PackPdo(map, values.data(), f.data.data());
      out.Send(f);
    }
  }
  dirty_ = true;
}

void CanOpenMaster::OnTpdo(DriveRuntime& d, int pdo, const CanFrame& frame, BusTime now) {
  if (pdo < 0 || pdo >= static_cast<int>(d.profile->tpdo.size())) {
    return;
  }
  const PdoMap& map = d.profile->tpdo[static_cast<std::size_t>(pdo)];
  std::array<uint64_t, PdoMap::kMaxEntries> raw{};
  if (!UnpackPdo(map, frame.data.data(), frame.len, raw.data())) {
    return;
  }
  for (int i = 0; i < map.count; ++i) {
    const DriveObject* obj = FindDriveObject(map.entries[i].index, map.entries[i].subindex);
    if (obj == nullptr) {
      continue;
    }
    const int64_t v = obj->is_signed ? SignExtend(raw[i], obj->bits) : static_cast<int64_t>(raw[i]);
    switch (obj->index) {
      case kObjStatusword:
        UpdateDriveState(d, static_cast<uint16_t>(v));
        break;
      case kObjPositionActual:
        d.position = static_cast<int32_t>(v);
        break;
      case kObjVelocityActual:
        d.velocity = static_cast<int32_t>(v);
        break;
      case kObjTorqueActual:
        d.torque = static_cast<int16_t>(v);
        break;
      case kObjErrorCode:
        if (v != 0) {
          d.error_code = static_cast<uint16_t>(v);
        }
        break;
      default:
        break;
    }
  }
  d.last_tpdo = now;
  dirty_ = true;
}

void CanOpenMaster::OnSensorTpdo(const Slave& s, int pdo, const CanFrame& frame, BusTime now) {
  const SensorNodeConfig& c = config_.sensors[static_cast<std::size_t>(s.index)];
  const auto slot = static_cast<std::size_t>(c.slot);
  if (c.kind == SensorKind::kInsole) {
    InsoleReading& r = sensors_work_.insole[slot];
    if (DecodeInsolePdo(pdo, frame, r)) {
      r.cells = c.cells;
      sensors_work_.insole_valid[slot] = true;
    }
  } else if (pdo == 0) {
    if (const auto r = DecodeCuffPdo(frame)) {
      sensors_work_.cuff[slot] = *r;
      sensors_work_.cuff_valid[slot] = true;
    }
  }
  sensors_work_.time_s = std::chrono::duration<double>(now - t0_).count();
  dirty_ = true;
}

void CanOpenMaster::Publish(BusTime now) {
  JointActuals a;
  a.time_s = std::chrono::duration<double>(now - t0_).count();
  a.sync_count = sync_count_;
  a.phase = phase_.load();
  const auto stale_after = 3 * config_.bus.sync_period;
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    const DriveRuntime& d = drives_[j];
    const JointDriveConfig& c = *d.cfg;
    DriveActual& o = a.drive[j];
    o.position_rad = c.CountsToPosition(d.position);
    o.velocity_rad_s = c.CountsToVelocity(d.velocity);
    o.torque_nm = c.TorqueFromPerMille(d.torque);
    o.target_rad = c.CountsToPosition(d.target);
    o.state = d.state;
    o.nmt = d.slave->heartbeat.state();
    o.statusword = d.statusword;
    o.error_code = d.error_code;
    uint32_t f = 0;
    if (d.slave->heartbeat.lost()) {
      f |= kDriveHeartbeatLost;
    }
    if (d.state == Cia402State::kFault || d.state == Cia402State::kFaultReactionActive) {
      f |= kDriveFault;
    }
    if (d.emcy) {
      f |= kDriveEmcy;
    }
    if (d.statusword & kSwFollowingError) {
      f |= kDriveFollowingError;
    }
    if (d.clamped) {
      f |= kDriveTargetClamped;
    }
    if (sync_active_ && sync_count_ > 3 && now - d.last_tpdo > stale_after) {
      f |= kDriveStale;
    }
    if (d.state != Cia402State::kOperationEnabled) {
      f |= kDriveNotEnabled;
    }
    if (d.bus_fault) {
      f |= kDriveBusFault;
    }
    o.flags = f;
  }
  std::lock_guard lock(snapshot_mutex_);
  actuals_ = a;
  sensors_ = sensors_work_;
  dirty_ = false;
}

}  // namespace exo::hw
