// CanOpenMaster's lifecycle (bus I/O thread): boot (reset communication, wait for boot-up),
// SDO configuration of every node, NMT start, the CiA 402 enable sequence, orderly stop.

#include <string>

#include "core/hw/canopen_master.h"
#include "core/hw/nmt.h"

namespace exo::hw {

void CanOpenMaster::StartBoot(BusTime now, CanFrameSink& out) {
  CancelSdo("boot");
  sync_active_ = false;
  for (Slave& s : slaves_) {
    s.booted = false;
    s.present = false;
    s.pending = 0;
    s.heartbeat.Reset();
  }
  for (DriveRuntime& d : drives_) {
    d.state = Cia402State::kUnknown;
    d.reached = d.dropped = d.emcy = d.clamped = d.bus_fault = d.reset_fault = false;
    d.error_code = 0;
    d.controlword = 0;
  }
  sensors_work_ = SensorActuals{};
  for (const Slave& s : slaves_) {
    out.Send(NmtFrame(NmtCommand::kResetCommunication, s.node));
  }
  deadline_ = now + config_.bus.boot_timeout;
  SetPhase(MasterPhase::kBooting);
  Event(EventType::kInfo, 0, static_cast<double>(slaves_.size()),
        "CAN boot: reset communication of %zu nodes", slaves_.size());
}

void CanOpenMaster::OnSetupResult(Slave& s, SetupTag tag, const SdoResult& r) {
  if (phase_ != MasterPhase::kConfiguring) {
    return;
  }
  --s.pending;
  if (!r.ok) {
    Event(EventType::kFault, static_cast<int32_t>(r.abort_code), s.node, "%s setup: %s",
          s.label.c_str(), r.message.c_str());
    CancelSdo("setup failed");
    SetPhase(MasterPhase::kFailed);
    return;
  }
  DriveRuntime* d = s.drive ? &drives_[s.index] : nullptr;
  switch (tag) {
    case SetupTag::kDeviceType:
      if (d != nullptr && (r.AsUnsigned() & 0xFFFF) != 402) {
        Event(EventType::kFault, 0, s.node, "%s: not a CiA 402 drive (0x1000 = 0x%08llX)",
              s.label.c_str(), static_cast<unsigned long long>(r.AsUnsigned()));
        CancelSdo("setup failed");
        SetPhase(MasterPhase::kFailed);
      }
      break;
    case SetupTag::kDeviceName:
      if (d != nullptr) {
        d->device_name = r.AsString();
        std::lock_guard lock(snapshot_mutex_);
        device_names_[s.index] = d->device_name;
      }
      Event(EventType::kInfo, 0, s.node, "%s: \"%s\"", s.label.c_str(), r.AsString().c_str());
      break;
    case SetupTag::kPositionActual:
      if (d != nullptr) {
        d->position = d->target = static_cast<int32_t>(r.AsSigned());
      }
      break;
    case SetupTag::kStatusword:
      if (d != nullptr) {
        UpdateDriveState(*d, static_cast<uint16_t>(r.AsUnsigned()));
      }
      break;
    case SetupTag::kNone:
      break;
  }
}

void CanOpenMaster::StartConfiguring() {
  SetPhase(MasterPhase::kConfiguring);
  for (Slave& s : slaves_) {
    if (!s.present) {
      continue;
    }
    const std::vector<SetupStep> steps =
        s.drive ? DriveSetupSteps(config_.drives[s.index], *drives_[s.index].profile, config_.bus)
                : SensorSetupSteps(config_.sensors[s.index], config_.bus);
    s.pending = static_cast<int>(steps.size());
    for (const SetupStep& step : steps) {
      Slave* sp = &s;
      const SetupTag tag = step.tag;
      Submit(s.node,
             SdoJob{step, [this, sp, tag](const SdoResult& r) { OnSetupResult(*sp, tag, r); }});
    }
  }
}

void CanOpenMaster::BeginEnable(BusTime now) {
  for (DriveRuntime& d : drives_) {
    d.reached = d.dropped = false;
  }
  {
    std::lock_guard lock(command_mutex_);
    seq_at_enable_ = command_.seq;
  }
  deadline_ = now + config_.bus.enable_timeout;
  SetPhase(MasterPhase::kEnabling);
}

void CanOpenMaster::StepPhase(BusTime now, CanFrameSink& out) {
  switch (phase_.load()) {
    case MasterPhase::kBooting: {
      bool drives_up = true, all_up = true;
      for (const Slave& s : slaves_) {
        all_up &= s.booted;
        if (s.drive) {
          drives_up &= s.booted;
        }
      }
      if (!all_up && now < deadline_) {
        return;
      }
      std::string missing;
      for (Slave& s : slaves_) {
        s.present = s.booted;
        if (!s.booted) {
          missing += (missing.empty() ? "" : ", ") + s.label;
        }
      }
      if (!drives_up) {
        Event(EventType::kFault, 0, 0, "CAN boot: no boot-up from %s", missing.c_str());
        SetPhase(MasterPhase::kFailed);
        return;
      }
      if (!missing.empty()) {
        Event(EventType::kInfo, 0, 0, "CAN boot: continuing without %s", missing.c_str());
      }
      StartConfiguring();
      return;
    }
    case MasterPhase::kConfiguring: {
      for (const Slave& s : slaves_) {
        if (s.present && s.pending > 0) {
          return;
        }
      }
      for (const Slave& s : slaves_) {
        if (s.present) {
          out.Send(NmtFrame(NmtCommand::kStart, s.node));
        }
      }
      sync_active_ = true;
      next_sync_ = now;
      BeginEnable(now);
      return;
    }
    case MasterPhase::kEnabling: {
      bool all = true;
      for (const DriveRuntime& d : drives_) {
        all &= d.state == Cia402State::kOperationEnabled;
      }
      if (all) {
        SetPhase(MasterPhase::kOperational);
        Event(EventType::kInfo, 0, 0, "all drives in Operation enabled (CSP)");
      } else if (now >= deadline_) {
        for (const DriveRuntime& d : drives_) {
          if (d.state == Cia402State::kOperationEnabled) {
            continue;
          }
          Event(EventType::kFault, d.error_code, d.slave->node,
                "%s did not reach Operation enabled (%s)", d.slave->label.c_str(),
                std::string(Cia402StateName(d.state)).c_str());
        }
        SetPhase(MasterPhase::kFailed);
      }
      return;
    }
    case MasterPhase::kStopping: {
      if (!releasing_) {
        bool all_off = true;
        for (const DriveRuntime& d : drives_) {
          all_off &= d.state != Cia402State::kOperationEnabled &&
                     d.state != Cia402State::kQuickStopActive &&
                     d.state != Cia402State::kSwitchedOn &&
                     d.state != Cia402State::kReadyToSwitchOn;
        }
        if (!all_off && now < deadline_) {
          return;
        }
        releasing_ = true;
        for (Slave& s : slaves_) {
          if (!s.present) {
            continue;
          }
          for (const SetupStep& step : DriveReleaseSteps()) {
            ++s.pending;
            Slave* sp = &s;
            Submit(s.node, SdoJob{step, [sp](const SdoResult&) { --sp->pending; }});
          }
        }
        return;
      }
      for (const Slave& s : slaves_) {
        if (s.present && s.pending > 0) {
          return;
        }
      }
      for (const Slave& s : slaves_) {
        if (s.present) {
          out.Send(NmtFrame(NmtCommand::kEnterPreOperational, s.node));
        }
      }
      sync_active_ = false;
      SetPhase(MasterPhase::kStopped);
      Event(EventType::kInfo, 0, 0, "CAN stopped: drives disabled, nodes pre-operational");
      return;
    }
    default:
      return;
  }
}

}  // namespace exo::hw
