#include "core/hw/sensor_frames.h"

#include <algorithm>
#include <cmath>

namespace exo::hw {

uint16_t PressureToRaw(double kpa) {
  const double raw = std::round(kpa / kPressureLsbKpa);
  return static_cast<uint16_t>(std::clamp(raw, 0.0, 65535.0));
}

int16_t ForceToRaw(double n) {
  const double raw = std::round(n / kForceLsbN);
  return static_cast<int16_t>(std::clamp(raw, -32767.0, 32767.0));
}

PdoMap InsolePdoMap(int pdo, int cells) {
  PdoMap map;
  for (int c = 4 * pdo; c < std::min(cells, 4 * pdo + 4); ++c) {
    map.Add({kObjInsolePressure, static_cast<uint8_t>(c + 1), 16});
  }
  return map;
}

PdoMap CuffPdoMap() {
  PdoMap map;
  map.Add({kObjCuffForce, 1, 16});
  map.Add({kObjCuffForce, 2, 16});
  map.Add({kObjCuffForce, 3, 16});
  map.Add({kObjCuffForce, 4, 8});
  map.Add({kObjCuffForce, 5, 8});
  return map;
}

bool DecodeInsolePdo(int pdo, const CanFrame& frame, InsoleReading& into) {
  if (frame.len < 2 || frame.len % 2 != 0 || pdo < 0 || pdo > 1) {
    return false;
  }
  const int n = frame.len / 2;
  for (int i = 0; i < n; ++i) {
    into.pressure_kpa[4 * pdo + i] = GetU16(&frame.data[2 * i]) * kPressureLsbKpa;
  }
  into.cells = std::max(into.cells, 4 * pdo + n);
  return true;
}

std::optional<CuffReading> DecodeCuffPdo(const CanFrame& frame) {
  if (frame.len < 8) {
    return std::nullopt;
  }
  CuffReading r;
  for (int i = 0; i < 3; ++i) {
    r.force_n[i] = static_cast<int16_t>(GetU16(&frame.data[2 * i])) * kForceLsbN;
  }
  r.sequence = frame.data[6];
  r.status = frame.data[7];
  return r;
}

}  // namespace exo::hw
