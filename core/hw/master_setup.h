#pragma once
// The SDO configuration a master writes to each slave at boot (configuration time only):
// heartbeat producer 0x1017, consumer of the master's heartbeat 0x1016, abort-connection
// option 0x6007, mode of operation 0x6060 = 8, software limits 0x607D, velocity limit 0x607F,
// and the PDO maps of the drive's profile (0x1400/0x1600 RPDOs, 0x1800/0x1A00 TPDOs, each
// disabled, mapped, typed synchronous and re-enabled). A plain list, testable without a bus.

#include <cstdint>
#include <string>
#include <vector>

#include "core/hw/drive_config.h"

namespace exo::hw {

/// What a read step's result is used for.
enum class SetupTag : uint8_t { kNone, kDeviceType, kDeviceName, kPositionActual, kStatusword };

/// One SDO transfer of the setup.
struct SetupStep {
  bool write = true;
  uint16_t index = 0;
  uint8_t subindex = 0;
  std::vector<uint8_t> data;  ///< write: little-endian value
  SetupTag tag = SetupTag::kNone;
};

/// Steps for a drive, in order.
std::vector<SetupStep> DriveSetupSteps(const JointDriveConfig& drive, const DriveProfile& profile,
                                       const BusSettings& bus);
/// Steps for a sensor node (its heartbeat and consumer; its PDO maps are fixed).
std::vector<SetupStep> SensorSetupSteps(const SensorNodeConfig& sensor, const BusSettings& bus);
/// Steps of an orderly stop: the drive no longer watches the master's heartbeat.
std::vector<SetupStep> DriveReleaseSteps();

}  // namespace exo::hw
