#include "core/hw/sensor_node.h"

namespace exo::hw {

ObjectDictionary SensorNode::MakeDictionary(const SensorNodeConfig& config) {
  using T = OdType;
  using A = OdAccess;
  ObjectDictionary od;
  SlaveIdentity id;
  id.node_id = config.node_id;
  id.device_type = 0x00000194;  // CiA 404-like measuring device
  if (config.kind == SensorKind::kInsole) {
    id.device_name = "ExoBalance sim insole " + config.location;
    id.product_code = 0x2100;
    id.default_tpdo.push_back(InsolePdoMap(0, config.cells));
    if (config.cells > 4) {
      id.default_tpdo.push_back(InsolePdoMap(1, config.cells));
    }
    od.AddNumber(kObjInsolePressure, 0, T::kU8, A::kConst, config.cells);
    for (int c = 1; c <= config.cells; ++c) {
      od.AddNumber(kObjInsolePressure, static_cast<uint8_t>(c), T::kU16, A::kReadOnly, 0, true);
    }
  } else {
    id.device_name = "ExoBalance sim cuff " + config.location;
    id.product_code = 0x2110;
    id.default_tpdo.push_back(CuffPdoMap());
    od.AddNumber(kObjCuffForce, 0, T::kU8, A::kConst, 5);
    for (uint8_t s = 1; s <= 3; ++s) {
      od.AddNumber(kObjCuffForce, s, T::kI16, A::kReadOnly, 0, true);
    }
    od.AddNumber(kObjCuffForce, 4, T::kU8, A::kReadOnly, 0, true);
    od.AddNumber(kObjCuffForce, 5, T::kU8, A::kReadOnly, 0, true);
  }
  CanOpenSlave::AddCommunicationObjects(od, id);
  od.SaveDefaults();
  return od;
}

SensorNode::SensorNode(const SensorNodeConfig& config)
    : config_(config), od_(MakeDictionary(config_)), slave_(config_.node_id, od_) {}

void SensorNode::OnStart(BusTime now, CanFrameSink& out) {
  slave_.Start(now, out);
  nmt_ = slave_.nmt_state();
}

void SensorNode::CopyValuesToDictionary() {
  std::lock_guard lock(mutex_);
  if (config_.kind == SensorKind::kInsole) {
    for (int c = 0; c < config_.cells; ++c) {
      od_.Set(kObjInsolePressure, static_cast<uint8_t>(c + 1), PressureToRaw(pressure_kpa_[c]));
    }
  } else {
    for (int i = 0; i < 3; ++i) {
      od_.Set(kObjCuffForce, static_cast<uint8_t>(i + 1), ForceToRaw(force_n_[i]));
    }
    od_.Set(kObjCuffForce, 4, sequence_++);
    od_.Set(kObjCuffForce, 5, status_);
  }
}

void SensorNode::OnFrame(const CanFrame& frame, BusTime now, CanFrameSink& out) {
  const SlaveFrameEffect effect = slave_.OnFrame(frame, now, out);
  if (effect.sync) {
    CopyValuesToDictionary();
    slave_.SendSyncTpdos(out);
    ++syncs_;
  }
  nmt_ = slave_.nmt_state();
}

void SensorNode::Poll(BusTime now, CanFrameSink& out) {
  if (clear_requested_.exchange(false)) {
    slave_.SetHeartbeatMuted(false);
    slave_.SetSilent(false);
  }
  const uint32_t req = requested_faults_.exchange(0);
  if (req & (1u << static_cast<int>(DriveFault::kHeartbeatLoss))) {
    slave_.SetHeartbeatMuted(true);
  }
  if (req & (1u << static_cast<int>(DriveFault::kBusOff))) {
    slave_.SetSilent(true);
  }
  slave_.Poll(now, out);
  slave_.TakeConsumerTimeout();  // a sensor has nothing to stop
  nmt_ = slave_.nmt_state();
}

void SensorNode::SetInsolePressures(const std::array<double, kMaxInsoleCells>& kpa) {
  std::lock_guard lock(mutex_);
  pressure_kpa_ = kpa;
}

void SensorNode::SetCuffForce(const std::array<double, 3>& force_n, uint8_t status) {
  std::lock_guard lock(mutex_);
  force_n_ = force_n;
  status_ = status;
}

void SensorNode::InjectFault(DriveFault fault) {
  requested_faults_.fetch_or(1u << static_cast<int>(fault));
}

void SensorNode::ClearInjectedFaults() { clear_requested_ = true; }

}  // namespace exo::hw
