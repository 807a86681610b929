#include "core/hw/canopen_master.h"

#include <cstdarg>
#include <cstdio>

#include "core/hw/cob_id.h"
#include "core/hw/drive_objects.h"
#include "core/hw/emcy.h"

namespace exo::hw {

std::string_view MasterPhaseName(MasterPhase p) {
  constexpr std::string_view kNames[] = {"idle",     "booting",     "configuring",
                                         "enabling", "operational", "quick stop",
                                         "stopping", "stopped",     "failed"};
  return kNames[static_cast<int>(p)];
}

CanOpenMaster::CanOpenMaster(const HwConfig& config) : config_(config), t0_(BusClock::now()) {
  slaves_.reserve(kExoJointCount + config_.sensors.size());
  char label[48];
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    const JointDriveConfig& d = config_.drives[j];
    Slave s;
    s.node = d.node_id;
    s.drive = true;
    s.index = static_cast<int>(j);
    std::snprintf(label, sizeof label, "%s (node %u)", std::string(d.key()).c_str(),
                  unsigned{d.node_id});
    s.label = label;
    s.heartbeat = HeartbeatConsumer(config_.bus.consumer_timeout);
    slaves_.push_back(std::move(s));
  }
  for (std::size_t i = 0; i < config_.sensors.size(); ++i) {
    const SensorNodeConfig& c = config_.sensors[i];
    Slave s;
    s.node = c.node_id;
    s.index = static_cast<int>(i);
    std::snprintf(label, sizeof label, "%s %s (node 0x%02X)",
                  c.kind == SensorKind::kInsole ? "insole" : "cuff", c.location.c_str(),
                  unsigned{c.node_id});
    s.label = label;
    s.heartbeat = HeartbeatConsumer(config_.bus.consumer_timeout);
    slaves_.push_back(std::move(s));
  }
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    drives_[j].cfg = &config_.drives[j];
    drives_[j].profile = &config_.ProfileOf(config_.drives[j]);
    drives_[j].slave = &slaves_[j];
  }
}

CanOpenMaster::~CanOpenMaster() = default;

// ---------------------------------------------------------------- other threads

void CanOpenMaster::Post(std::function<void(BusTime, CanFrameSink&)> fn) {
  std::lock_guard lock(inbox_mutex_);
  inbox_.push_back(std::move(fn));
}

void CanOpenMaster::RequestBoot() {
  Post([this](BusTime now, CanFrameSink& out) { StartBoot(now, out); });
}

void CanOpenMaster::RequestEnable() {
  Post([this](BusTime now, CanFrameSink&) {
    if (sync_active_ && phase_ != MasterPhase::kStopping) {
      BeginEnable(now);
    }
  });
}

void CanOpenMaster::RequestFaultReset() {
  Post([this](BusTime now, CanFrameSink&) {
    for (DriveRuntime& d : drives_) {
      d.reset_fault = d.state == Cia402State::kFault;
      d.emcy = false;
      d.error_code = 0;
    }
    dirty_ = true;
    if (sync_active_ && phase_ != MasterPhase::kStopping) {
      BeginEnable(now);
    }
  });
}

void CanOpenMaster::RequestShutdown() {
  Post([this](BusTime now, CanFrameSink&) {
    if (!sync_active_) {
      CancelSdo("shutdown");
      SetPhase(MasterPhase::kStopped);
      return;
    }
    releasing_ = false;
    deadline_ = now + config_.bus.enable_timeout;
    SetPhase(MasterPhase::kStopping);
  });
}

bool CanOpenMaster::WaitForPhase(MasterPhase phase, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(phase_mutex_);
  phase_cv_.wait_for(lock, timeout, [&] {
    return phase_ == phase || (phase != MasterPhase::kFailed && phase_ == MasterPhase::kFailed);
  });
  return phase_ == phase;
}

std::future<SdoResult> CanOpenMaster::ReadSdo(uint8_t node, uint16_t index, uint8_t sub) {
  return QueueSdo(node, SetupStep{false, index, sub, {}, SetupTag::kNone});
}

std::future<SdoResult> CanOpenMaster::WriteSdo(uint8_t node, uint16_t index, uint8_t sub,
                                               std::vector<uint8_t> data) {
  return QueueSdo(node, SetupStep{true, index, sub, std::move(data), SetupTag::kNone});
}

std::future<SdoResult> CanOpenMaster::QueueSdo(uint8_t node, SetupStep step) {
  auto promise = std::make_shared<std::promise<SdoResult>>();
  std::future<SdoResult> f = promise->get_future();
  if (node == 0 || node > kMaxNodeId) {
    SdoResult r;
    r.node = node;
    r.index = step.index;
    r.subindex = step.subindex;
    r.write = step.write;
    r.message = "SDO: node id " + std::to_string(node) + " outside 1..127";
    promise->set_value(r);
    return f;
  }
  Post([this, node, step = std::move(step), promise](BusTime, CanFrameSink&) {
    Submit(node, SdoJob{step, [promise](const SdoResult& r) { promise->set_value(r); }});
  });
  return f;
}

std::string CanOpenMaster::DeviceName(ExoJoint joint) const {
  std::lock_guard lock(snapshot_mutex_);
  return device_names_[static_cast<std::size_t>(joint)];
}

void CanOpenMaster::WriteTargets(const std::array<double, kExoJointCount>& q_rad,
                                 const std::array<double, kExoJointCount>& qd_rad_s) noexcept {
  std::lock_guard lock(command_mutex_);
  command_.q = q_rad;
  command_.qd = qd_rad_s;
  ++command_.seq;
}

JointActuals CanOpenMaster::LatestActuals() const noexcept {
  std::lock_guard lock(snapshot_mutex_);
  return actuals_;
}

SensorActuals CanOpenMaster::LatestSensors() const noexcept {
  std::lock_guard lock(snapshot_mutex_);
  return sensors_;
}

void CanOpenMaster::RequestQuickStop() noexcept { quick_stop_request_ = true; }

// ---------------------------------------------------------------- I/O thread

void CanOpenMaster::SetPhase(MasterPhase p) {
  {
    std::lock_guard lock(phase_mutex_);
    phase_ = p;
  }
  // whoever wakes up on the new phase sees the snapshot that led to it
  Publish(last_now_);
  phase_cv_.notify_all();
}

void CanOpenMaster::Event(EventType type, int32_t code, double value, const char* fmt, ...) {
  char text[96];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(text, sizeof text, fmt, args);
  va_end(args);
  const double t = std::chrono::duration<double>(BusClock::now() - t0_).count();
  events_.Push(SessionEvent::Make(t, type, text, code, value));
}

CanOpenMaster::Slave* CanOpenMaster::FindSlave(uint8_t node) {
  for (Slave& s : slaves_) {
    if (s.node == node) {
      return &s;
    }
  }
  return nullptr;
}

void CanOpenMaster::Submit(uint8_t node, SdoJob job) {
  auto it = channels_.try_emplace(node, node, config_.bus.sdo_timeout).first;
  it->second.queue.push_back(std::move(job));
}

void CanOpenMaster::StartNextSdo(SdoChannel& ch, BusTime now, CanFrameSink& out) {
  if (ch.client.Busy() || ch.queue.empty()) {
    return;
  }
  SdoJob job = std::move(ch.queue.front());
  ch.queue.pop_front();
  ch.done = std::move(job.done);
  out.Send(job.step.write ? ch.client.StartDownload(job.step.index, job.step.subindex,
                                                    std::move(job.step.data), now)
                          : ch.client.StartUpload(job.step.index, job.step.subindex, now));
}

void CanOpenMaster::ServiceSdo(BusTime now, CanFrameSink& out) {
  for (auto& [node, ch] : channels_) {
    if (auto abort = ch.client.CheckTimeout(now)) {
      out.Send(*abort);
    }
    if (auto result = ch.client.TakeResult()) {
      auto done = std::move(ch.done);
      if (done) {
        done(*result);
      }
    }
    StartNextSdo(ch, now, out);
  }
}

void CanOpenMaster::CancelSdo(const std::string& why) {
  for (auto& [node, ch] : channels_) {
    while (!ch.queue.empty()) {
      SdoJob job = std::move(ch.queue.front());
      ch.queue.pop_front();
      SdoResult r;
      r.node = node;
      r.index = job.step.index;
      r.subindex = job.step.subindex;
      r.write = job.step.write;
      r.message = "SDO cancelled: " + why;
      if (job.done) {
        job.done(r);
      }
    }
  }
}

void CanOpenMaster::OnStart(BusTime now, CanFrameSink& /*out*/) {
  last_now_ = now;
  started_ = true;
  next_heartbeat_ = now;
}

void CanOpenMaster::OnHeartbeatFrame(Slave& s, NmtState state, BusTime now) {
  if (state == NmtState::kBootUp) {
    if (phase_ == MasterPhase::kBooting) {
      s.booted = true;
    } else if (s.present && sync_active_) {
      Event(EventType::kFault, 0, s.node, "%s rebooted unexpectedly", s.label.c_str());
      s.heartbeat.Reset();
      if (s.drive && drives_[s.index].reached) {
        drives_[s.index].dropped = true;
      }
    }
    return;
  }
  const NmtState before = s.heartbeat.state();
  const bool was_seen = s.heartbeat.seen();
  if (s.heartbeat.OnHeartbeat(state, now)) {
    Event(EventType::kInfo, 0, s.node, "%s heartbeat back (%s)", s.label.c_str(),
          std::string(NmtStateName(state)).c_str());
  }
  if (was_seen && sync_active_ && before == NmtState::kOperational && state != before) {
    Event(EventType::kFault, 0, s.node, "%s left NMT operational (now %s)", s.label.c_str(),
          std::string(NmtStateName(state)).c_str());
  }
  dirty_ = true;
}

void CanOpenMaster::CheckHeartbeats(BusTime now) {
  for (Slave& s : slaves_) {
    if (!s.present || !s.heartbeat.CheckLost(now)) {
      continue;
    }
    Event(EventType::kFault, kEmcyHeartbeat, s.node, "%s heartbeat lost (none for %lld ms)",
          s.label.c_str(), static_cast<long long>(s.heartbeat.timeout().count()));
    dirty_ = true;
  }
}

void CanOpenMaster::OnFrame(const CanFrame& frame, BusTime now, CanFrameSink& out) {
  last_now_ = now;
  const CobInfo cob = DecodeCobId(frame.id);
  switch (cob.function) {
    case CobFunction::kSdoTx: {
      auto it = channels_.find(cob.node);
      if (it == channels_.end()) {
        return;
      }
      SdoChannel& ch = it->second;
      if (auto next = ch.client.OnResponse(frame, now)) {
        out.Send(*next);
      }
      if (auto result = ch.client.TakeResult()) {
        auto done = std::move(ch.done);
        if (done) {
          done(*result);
        }
      }
      StartNextSdo(ch, now, out);
      return;
    }
    case CobFunction::kHeartbeat: {
      Slave* s = FindSlave(cob.node);
      if (const auto state = DecodeHeartbeat(frame); s != nullptr && state) {
        OnHeartbeatFrame(*s, *state, now);
      }
      return;
    }
    case CobFunction::kEmcy: {
      Slave* s = FindSlave(cob.node);
      const std::optional<EmcyMessage> m = DecodeEmcy(frame);
      if (s == nullptr || !m) {
        return;
      }
      if (s->drive) {
        DriveRuntime& d = drives_[s->index];
        d.emcy = m->error_code != kEmcyNoError;
        d.error_code = m->error_code;
      }
      Event(m->error_code == kEmcyNoError ? EventType::kInfo : EventType::kFault, m->error_code,
            s->node, "%s EMCY 0x%04X %s (%s)", s->label.c_str(), unsigned{m->error_code},
            std::string(EmcyCodeText(m->error_code)).c_str(),
            ErrorRegisterText(m->error_register).c_str());
      dirty_ = true;
      return;
    }
    case CobFunction::kTpdo: {
      Slave* s = FindSlave(cob.node);
      if (s == nullptr || !s->present) {
        return;
      }
      if (s->drive) {
        OnTpdo(drives_[s->index], cob.pdo, frame, now);
      } else {
        OnSensorTpdo(*s, cob.pdo, frame, now);
      }
      return;
    }
    default:
      return;
  }
}

void CanOpenMaster::OnBusFault(BusFault fault, BusTime /*now*/) {
  constexpr const char* kNames[] = {"bus-off", "error passive", "disconnected", "write failed",
                                    "device error"};
  Event(EventType::kFault, static_cast<int32_t>(fault), 0, "CAN bus: %s",
        kNames[static_cast<int>(fault)]);
  if (fault == BusFault::kBusOff || fault == BusFault::kDisconnected) {
    for (DriveRuntime& d : drives_) {
      d.bus_fault = true;
    }
  }
  dirty_ = true;
}

void CanOpenMaster::Poll(BusTime now, CanFrameSink& out) {
  last_now_ = now;
  std::vector<std::function<void(BusTime, CanFrameSink&)>> inbox;
  {
    std::lock_guard lock(inbox_mutex_);
    inbox.swap(inbox_);
  }
  for (auto& fn : inbox) {
    fn(now, out);
  }
  if (quick_stop_request_.exchange(false) &&
      (phase_ == MasterPhase::kEnabling || phase_ == MasterPhase::kOperational)) {
    SetPhase(MasterPhase::kQuickStop);
    Event(EventType::kSafetyReaction, 0, 0, "quick stop of all drives");
  }
  if (started_ && now >= next_heartbeat_) {
    out.Send(HeartbeatFrame(config_.bus.master_node_id, NmtState::kOperational));
    next_heartbeat_ += config_.bus.master_heartbeat;
    if (next_heartbeat_ < now) {
      next_heartbeat_ = now + config_.bus.master_heartbeat;
    }
  }
  CheckHeartbeats(now);
  ServiceSdo(now, out);
  StepPhase(now, out);
  if (sync_active_ && now >= next_sync_) {
    RunCycle(now, out);
    next_sync_ += config_.bus.sync_period;
    if (now - next_sync_ > 5 * config_.bus.sync_period) {
      next_sync_ = now + config_.bus.sync_period;
    }
  }
  if (dirty_) {
    Publish(now);
  }
}

}  // namespace exo::hw
