#include "core/hw/master_setup.h"

#include "core/hw/cob_id.h"
#include "core/hw/drive_objects.h"
#include "core/hw/sdo_client.h"

namespace exo::hw {
namespace {

constexpr uint32_t kCobInvalid = 0x80000000u;

SetupStep Write(uint16_t index, uint8_t sub, uint64_t value, std::size_t size) {
  return SetupStep{true, index, sub, LittleEndianBytes(value, size), SetupTag::kNone};
}
SetupStep Read(uint16_t index, uint8_t sub, SetupTag tag) {
  return SetupStep{false, index, sub, {}, tag};
}

void AddCommunication(std::vector<SetupStep>& s, const BusSettings& bus) {
  s.push_back(Write(0x1017, 0, static_cast<uint64_t>(bus.drive_heartbeat.count()), 2));
  const uint32_t consumer =
      (uint32_t{bus.master_node_id} << 16) | static_cast<uint32_t>(bus.consumer_timeout.count());
  s.push_back(Write(0x1016, 1, consumer, 4));
}

void AddPdos(std::vector<SetupStep>& s, uint8_t node, const std::vector<PdoMap>& maps, bool rx) {
  for (int p = 0; p < 4; ++p) {
    const auto comm = static_cast<uint16_t>((rx ? 0x1400 : 0x1800) + p);
    const auto map = static_cast<uint16_t>((rx ? 0x1600 : 0x1A00) + p);
    const uint32_t cob = rx ? RpdoCobId(p, node) : TpdoCobId(p, node);
    s.push_back(Write(comm, 1, cob | kCobInvalid, 4));  // disable before remapping
    if (p >= static_cast<int>(maps.size())) {
      continue;  // unused PDOs stay disabled
    }
    s.push_back(Write(map, 0, 0, 1));
    for (int e = 0; e < maps[p].count; ++e) {
      s.push_back(
          Write(map, static_cast<uint8_t>(e + 1), EncodeMappingEntry(maps[p].entries[e]), 4));
    }
    s.push_back(Write(map, 0, maps[p].count, 1));
    s.push_back(Write(comm, 2, 1, 1));  // synchronous, every SYNC
    s.push_back(Write(comm, 1, cob, 4));
  }
}

}  // namespace

std::vector<SetupStep> DriveSetupSteps(const JointDriveConfig& drive, const DriveProfile& profile,
                                       const BusSettings& bus) {
  std::vector<SetupStep> s;
  s.push_back(Read(0x1000, 0, SetupTag::kDeviceType));
  s.push_back(Read(0x1008, 0, SetupTag::kDeviceName));  // usually segmented
  AddCommunication(s, bus);
  s.push_back(
      Write(kObjAbortConnection, 0, static_cast<uint16_t>(drive.abort_connection_option), 2));
  s.push_back(Write(kObjModeOfOperation, 0, static_cast<uint8_t>(kModeCyclicSyncPosition), 1));
  const std::array<int32_t, 2> limits = drive.LimitCounts();
  s.push_back(Write(kObjSoftwareLimits, 1, static_cast<uint32_t>(limits[0]), 4));
  s.push_back(Write(kObjSoftwareLimits, 2, static_cast<uint32_t>(limits[1]), 4));
  const int32_t vmax = drive.VelocityToCounts(drive.velocity_limit_rad_s);
  s.push_back(Write(kObjMaxProfileVelocity, 0, static_cast<uint32_t>(vmax < 0 ? -vmax : vmax), 4));
  AddPdos(s, drive.node_id, profile.rpdo, true);
  AddPdos(s, drive.node_id, profile.tpdo, false);
  s.push_back(Read(kObjPositionActual, 0, SetupTag::kPositionActual));
  s.push_back(Read(kObjStatusword, 0, SetupTag::kStatusword));
  return s;
}

std::vector<SetupStep> SensorSetupSteps(const SensorNodeConfig& /*sensor*/,
                                        const BusSettings& bus) {
  std::vector<SetupStep> s;
  s.push_back(Read(0x1008, 0, SetupTag::kDeviceName));
  AddCommunication(s, bus);
  return s;
}

std::vector<SetupStep> DriveReleaseSteps() { return {Write(0x1016, 1, 0, 4)}; }

}  // namespace exo::hw
