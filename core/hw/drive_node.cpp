#include "core/hw/drive_node.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/hw/drive_config.h"
#include "core/hw/drive_objects.h"
#include "core/hw/emcy.h"

namespace exo::hw {
namespace {

constexpr std::string_view kFaultNames[] = {"heartbeat-loss", "emcy", "bus-off", "stuck-joint"};

double Clamp(double v, double limit) { return std::clamp(v, -limit, limit); }

// moves v towards 0 by at most dv
double Decelerate(double v, double dv) {
  return v > 0 ? std::max(0.0, v - dv) : std::min(0.0, v + dv);
}

}  // namespace

std::string_view DriveFaultName(DriveFault f) { return kFaultNames[static_cast<int>(f)]; }

std::optional<DriveFault> ParseDriveFault(std::string_view name) {
  for (int i = 0; i < 4; ++i) {
    if (kFaultNames[i] == name) {
      return static_cast<DriveFault>(i);
    }
  }
  return std::nullopt;
}

DriveNodeParams DriveNodeParams::FromConfig(const JointDriveConfig& joint) {
  DriveNodeParams p;
  p.node_id = joint.node_id;
  p.device_name = "ExoBalance sim drive " + std::string(joint.key());
  p.initial_position_counts = joint.zero_offset_counts;
  // the hardware can do a little more than the configured joint limit
  p.max_velocity_counts_s = 1.5 * joint.velocity_limit_rad_s * joint.CountsPerRad();
  p.max_accel_counts_s2 = 60.0 * joint.CountsPerRad();  // 60 rad/s^2
  p.following_window_counts = 0.05 * joint.CountsPerRad();
  return p;
}

DriveNode::DriveNode(DriveNodeParams params)
    : params_(std::move(params)), od_(MakeDictionary(params_)), slave_(params_.node_id, od_) {
  ResetApplication();
  Publish();
}

ObjectDictionary DriveNode::MakeDictionary(const DriveNodeParams& params) {
  using T = OdType;
  using A = OdAccess;
  ObjectDictionary od;
  SlaveIdentity id;
  id.node_id = params.node_id;
  id.device_type = kDeviceTypeServo;
  id.device_name = params.device_name;
  id.product_code = 0x402;
  // factory mapping as many CiA 402 drives ship it; the master remaps
  PdoMap rpdo, tpdo;
  rpdo.Add({kObjControlword, 0, 16});
  tpdo.Add({kObjStatusword, 0, 16});
  id.default_rpdo = {rpdo};
  id.default_tpdo = {tpdo};
  CanOpenSlave::AddCommunicationObjects(od, id);
  od.AddString(0x2000, 0, A::kReadWrite, "");  // free text label (segmented download)
  od.AddNumber(kObjAbortConnection, 0, T::kI16, A::kReadWrite, 1, false, 0, 3);
  od.AddNumber(kObjErrorCode, 0, T::kU16, A::kReadOnly, 0, true);
  od.AddNumber(kObjControlword, 0, T::kU16, A::kReadWrite, 0, true);
  od.AddNumber(kObjStatusword, 0, T::kU16, A::kReadOnly, 0, true);
  od.AddNumber(kObjQuickStopOption, 0, T::kI16, A::kReadWrite, 6, false, 0, 8);
  od.AddNumber(kObjModeOfOperation, 0, T::kI8, A::kReadWrite, 0, true, 8, 8);  // CSP only
  od.AddNumber(kObjModeDisplay, 0, T::kI8, A::kReadOnly, 0, true);
  od.AddNumber(kObjPositionActual, 0, T::kI32, A::kReadOnly, 0, true);
  od.AddNumber(kObjVelocityActual, 0, T::kI32, A::kReadOnly, 0, true);
  od.AddNumber(kObjTargetTorque, 0, T::kI16, A::kReadWrite, 0, true);
  od.AddNumber(kObjTorqueActual, 0, T::kI16, A::kReadOnly, 0, true);
  od.AddNumber(kObjTargetPosition, 0, T::kI32, A::kReadWrite, 0, true);
  od.AddNumber(kObjSoftwareLimits, 0, T::kU8, A::kConst, 2);
  od.AddNumber(kObjSoftwareLimits, 1, T::kI32, A::kReadWrite, 0);
  od.AddNumber(kObjSoftwareLimits, 2, T::kI32, A::kReadWrite, 0);
  od.AddNumber(kObjMaxProfileVelocity, 0, T::kU32, A::kReadWrite, 0);
  od.AddNumber(kObjQuickStopDecel, 0, T::kU32, A::kReadWrite,
               static_cast<int64_t>(params.max_accel_counts_s2));
  od.AddNumber(kObjVelocityOffset, 0, T::kI32, A::kReadWrite, 0, true);
  od.AddNumber(kObjTorqueOffset, 0, T::kI16, A::kReadWrite, 0, true);
  od.AddNumber(kObjMaxAcceleration, 0, T::kU32, A::kReadWrite,
               static_cast<int64_t>(params.max_accel_counts_s2));
  od.AddNumber(kObjFollowingError, 0, T::kI32, A::kReadOnly, 0, true);
  od.AddNumber(kObjTargetVelocity, 0, T::kI32, A::kReadWrite, 0, true);
  od.SaveDefaults();
  return od;
}

void DriveNode::ResetApplication() {
  state_ = Cia402State::kNotReadyToSwitchOn;
  prev_cw_ = 0;
  if (!started_) {
    position_ = params_.initial_position_counts;  // the motor does not move on reset
  }
  velocity_ = 0;
  accel_ = 0;
  target_ = position_;
  target_velocity_ = 0;
  od_.Set(kObjTargetPosition, 0, static_cast<int64_t>(std::llround(position_)));
  UpdateObjects();
}

void DriveNode::OnStart(BusTime now, CanFrameSink& out) {
  start_time_ = now;
  last_poll_ = now;
  started_ = true;
  slave_.Start(now, out);
  Publish();
}

void DriveNode::EnterFault(uint16_t error_code, uint8_t error_register, CanFrameSink& out,
                           bool send_emcy) {
  if (state_ == Cia402State::kFault || state_ == Cia402State::kFaultReactionActive) {
    return;
  }
  state_ = Cia402State::kFaultReactionActive;
  od_.Set(kObjErrorCode, 0, error_code);
  if (send_emcy) {
    slave_.SendEmcy(error_code, error_register, out);
  }
}

void DriveNode::Apply(DriveFault fault, CanFrameSink& out) {
  switch (fault) {
    case DriveFault::kHeartbeatLoss:
      heartbeat_muted_ = true;
      slave_.SetHeartbeatMuted(true);
      break;
    case DriveFault::kBusOff:
      slave_.SetSilent(true);
      break;
    case DriveFault::kStuckJoint:
      stuck_ = true;
      break;
    case DriveFault::kEmcy:
      EnterFault(kEmcyOverCurrent, kErrCurrent, out);
      break;
  }
}

void DriveNode::ApplyAbortConnection(CanFrameSink& out) {
  // 0x6007: the drive must not go on obeying a master that is gone
  ++abort_reactions_;
  switch (od_.Get(kObjAbortConnection, 0)) {
    case 1:
      EnterFault(kEmcyHeartbeat, kErrCommunication, out, false);  // the slave sent the EMCY
      break;
    case 2:
      state_ = Cia402State::kSwitchOnDisabled;
      break;
    case 3:
      if (state_ == Cia402State::kOperationEnabled) {
        state_ = Cia402State::kQuickStopActive;
      } else if (state_ == Cia402State::kReadyToSwitchOn || state_ == Cia402State::kSwitchedOn) {
        state_ = Cia402State::kSwitchOnDisabled;
      }
      break;
    default:
      break;  // 0: no action
  }
}

void DriveNode::ProcessControlword(CanFrameSink& out) {
  const auto cw = static_cast<uint16_t>(od_.Get(kObjControlword, 0));
  const Cia402State before = state_;
  state_ =
      ApplyControlword(state_, cw, prev_cw_, static_cast<int16_t>(od_.Get(kObjQuickStopOption, 0)));
  prev_cw_ = cw;
  if (before == Cia402State::kFault && state_ == Cia402State::kSwitchOnDisabled) {
    od_.Set(kObjErrorCode, 0, 0);
    slave_.SendEmcy(kEmcyNoError, 0, out);  // error reset
  }
  if (state_ == Cia402State::kOperationEnabled && before != state_) {
    velocity_ = 0;  // the brake releases with the motor at rest
  }
}

void DriveNode::OnSync() {
  ++sync_count_;
  // CSP: the target latched at SYNC is followed until the next one
  double target = static_cast<double>(od_.Get(kObjTargetPosition, 0));
  const int64_t lo = od_.Get(kObjSoftwareLimits, 1), hi = od_.Get(kObjSoftwareLimits, 2);
  if (lo < hi) {
    target = std::clamp(target, double(lo), double(hi));
  }
  target_ = target;
  target_velocity_ =
      static_cast<double>(od_.Get(kObjTargetVelocity, 0) + od_.Get(kObjVelocityOffset, 0));
}

void DriveNode::OnFrame(const CanFrame& frame, BusTime now, CanFrameSink& out) {
  const uint64_t writes = od_.write_count();
  const SlaveFrameEffect effect = slave_.OnFrame(frame, now, out);
  if (effect.reset_application) {
    ResetApplication();
  }
  // the controlword is a command: it acts when written (SDO, or an RPDO applied at SYNC),
  // so a stale enable in the dictionary cannot undo an abort-connection reaction
  if (od_.write_count() != writes || effect.rpdo_applied) {
    ProcessControlword(out);
  }
  if (effect.sync) {
    OnSync();
    UpdateObjects();
    slave_.SendSyncTpdos(out);
  }
  Publish();
}

void DriveNode::Integrate(double dt) {
  const double vmax_od = static_cast<double>(od_.Get(kObjMaxProfileVelocity, 0));
  const double vmax = vmax_od > 0 ? std::min(vmax_od, params_.max_velocity_counts_s)
                                  : params_.max_velocity_counts_s;
  const double amax = params_.max_accel_counts_s2;
  const double v_before = velocity_;
  switch (state_) {
    case Cia402State::kOperationEnabled:
      if (od_.Get(kObjModeOfOperation, 0) == kModeCyclicSyncPosition) {
        const double w = 2.0 * std::numbers::pi * params_.natural_frequency_hz;
        const double a = w * w * (target_ - position_) +
                         2.0 * params_.damping * w * (target_velocity_ - velocity_);
        velocity_ = Clamp(velocity_ + Clamp(a, amax) * dt, vmax);
      } else {
        velocity_ = Decelerate(velocity_, amax * dt);  // no supported mode: hold
      }
      break;
    case Cia402State::kQuickStopActive:
    case Cia402State::kFaultReactionActive: {
      const double decel = static_cast<double>(od_.Get(kObjQuickStopDecel, 0));
      velocity_ = Decelerate(velocity_, (decel > 0 ? decel : amax) * dt);
      if (velocity_ == 0) {
        if (state_ == Cia402State::kFaultReactionActive) {
          state_ = Cia402State::kFault;
        } else if (!QuickStopStays(static_cast<int16_t>(od_.Get(kObjQuickStopOption, 0)))) {
          state_ = Cia402State::kSwitchOnDisabled;
        }
      }
      break;
    }
    default:
      velocity_ *= std::exp(-dt / 0.05);  // power stage off: the joint coasts to rest
      if (std::abs(velocity_) < 1.0) {
        velocity_ = 0;
      }
      break;
  }
  if (stuck_) {
    velocity_ = 0;
  }
  position_ += velocity_ * dt;
  accel_ = (velocity_ - v_before) / dt;
}

void DriveNode::UpdateObjects() {
  const bool csp = od_.Get(kObjModeOfOperation, 0) == kModeCyclicSyncPosition;
  const double error = target_ - position_;
  uint16_t sw = StatuswordOf(state_) | kSwRemote;
  if (state_ == Cia402State::kOperationEnabled && csp) {
    if (!stuck_) {
      sw |= kSwTargetIgnored;  // CSP bit 12: drive follows the command value
    }
    if (std::abs(error) > params_.following_window_counts) {
      sw |= kSwFollowingError;
    }
  }
  if (std::abs(error) < params_.following_window_counts / 10 && velocity_ == 0) {
    sw |= kSwTargetReached;
  }
  od_.Set(kObjStatusword, 0, sw);
  od_.Set(kObjModeDisplay, 0, od_.Get(kObjModeOfOperation, 0));
  od_.Set(kObjPositionActual, 0, std::llround(position_));
  od_.Set(kObjVelocityActual, 0, std::llround(velocity_));
  od_.Set(kObjFollowingError, 0, std::llround(error));
  od_.Set(kObjTorqueActual, 0,
          std::llround(std::clamp(1000.0 * accel_ / params_.max_accel_counts_s2, -1000.0, 1000.0)));
}

void DriveNode::Poll(BusTime now, CanFrameSink& out) {
  if (!started_) {
    return;
  }
  if (clear_requested_.exchange(false)) {
    heartbeat_muted_ = false;
    slave_.SetHeartbeatMuted(false);
    slave_.SetSilent(false);
    stuck_ = false;
  }
  {
    std::lock_guard lock(mutex_);
    for (auto it = scheduled_.begin(); it != scheduled_.end();) {
      if (now - start_time_ >= it->second) {
        requested_faults_.fetch_or(1u << static_cast<int>(it->first));
        it = scheduled_.erase(it);
      } else {
        ++it;
      }
    }
  }
  if (const uint32_t req = requested_faults_.exchange(0); req != 0) {
    for (int f = 0; f < 4; ++f) {
      if (req & (1u << f)) {
        Apply(static_cast<DriveFault>(f), out);
      }
    }
  }
  if (state_ == Cia402State::kNotReadyToSwitchOn) {
    state_ = Cia402State::kSwitchOnDisabled;  // 1
  }
  slave_.Poll(now, out);
  if (slave_.TakeConsumerTimeout()) {
    ApplyAbortConnection(out);
  }

  double dt = std::chrono::duration<double>(now - last_poll_).count();
  last_poll_ = now;
  dt = std::min(dt, 0.05);  // a stalled thread does not make the joint jump
  while (dt > 1e-9) {
    const double step = std::min(dt, 0.001);
    Integrate(step);
    dt -= step;
  }
  UpdateObjects();
  Publish();
}

void DriveNode::Publish() {
  DriveNodeStatus s;
  s.state = state_;
  s.nmt = slave_.nmt_state();
  s.statusword = static_cast<uint16_t>(od_.Get(kObjStatusword, 0));
  s.controlword = static_cast<uint16_t>(od_.Get(kObjControlword, 0));
  s.mode = static_cast<int8_t>(od_.Get(kObjModeOfOperation, 0));
  s.position_counts = static_cast<int32_t>(od_.Get(kObjPositionActual, 0));
  s.velocity_counts_s = static_cast<int32_t>(od_.Get(kObjVelocityActual, 0));
  s.target_counts = static_cast<int32_t>(std::llround(target_));
  s.torque_per_mille = static_cast<int16_t>(od_.Get(kObjTorqueActual, 0));
  s.error_code = static_cast<uint16_t>(od_.Get(kObjErrorCode, 0));
  s.sync_count = sync_count_;
  s.abort_reactions = abort_reactions_;
  s.master_lost = slave_.consumer_lost();
  s.silent = slave_.silent();
  s.stuck = stuck_;
  s.heartbeat_muted = heartbeat_muted_;
  std::lock_guard lock(mutex_);
  status_ = s;
}

DriveNodeStatus DriveNode::Status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

void DriveNode::InjectFault(DriveFault fault) {
  requested_faults_.fetch_or(1u << static_cast<int>(fault));
}

void DriveNode::ScheduleFault(DriveFault fault, std::chrono::milliseconds after) {
  std::lock_guard lock(mutex_);
  scheduled_.emplace_back(fault, after);
}

void DriveNode::ClearInjectedFaults() { clear_requested_ = true; }

}  // namespace exo::hw
