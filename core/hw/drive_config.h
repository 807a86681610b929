#pragma once
// Configuration of the exoskeleton's CAN bus, loaded from a JSON file
// (resources/hw/exo_drives.json, format described in core/hw/README.md): bus settings, PDO
// maps per drive profile, one JointDriveConfig per motorised joint (counts <-> rad), and the
// sensor nodes. Loading validates everything and throws HwConfigError naming the file, the
// field, the value and what was expected; nothing is half-loaded.

#include <array>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/gait/joints.h"
#include "core/hw/pdo_mapping.h"

namespace exo::hw {

/// A configuration file could not be loaded; what() names file, field, value, expectation.
class HwConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bus-wide settings ("bus" object).
struct BusSettings {
  std::string plugin = "socketcan";  ///< QCanBus plugin: socketcan on the clinic machine
  std::string interface = "can0";    ///< plugin interface (virtualcan: can0/can1 or tcp://...)
  uint8_t master_node_id = 127;      ///< node id of the master's heartbeat (0x700 + id)
  std::chrono::milliseconds master_heartbeat{100};  ///< master's producer period
  std::chrono::milliseconds drive_heartbeat{100};   ///< 0x1017 written to each slave
  std::chrono::milliseconds consumer_timeout{250};  ///< both directions, <= 300 ms
  std::chrono::microseconds sync_period{20000};     ///< SYNC = control period
  std::chrono::milliseconds sdo_timeout{200};
  std::chrono::milliseconds boot_timeout{3000};    ///< wait for boot-up messages
  std::chrono::milliseconds enable_timeout{2000};  ///< CiA 402 enable sequence
};

/// PDO maps of a kind of drive ("profiles" object): RPDO1.. and TPDO1.. (at most 4 each).
struct DriveProfile {
  std::string name;
  std::vector<PdoMap> rpdo;
  std::vector<PdoMap> tpdo;
};

/// One motorised joint's drive ("drives" array).
struct JointDriveConfig {
  ExoJoint joint = ExoJoint::kRightHip;
  uint8_t node_id = 0;
  std::string profile;                ///< name of a DriveProfile
  double encoder_counts_per_rev = 0;  ///< motor-side encoder counts per motor revolution
  double gear_ratio = 0;              ///< motor revolutions per joint revolution
  int sign = 1;                       ///< +1 / -1: drive direction vs model angle
  int32_t zero_offset_counts = 0;     ///< counts at model angle 0
  double position_min_rad = 0;        ///< model convention (core/gait/joints.h)
  double position_max_rad = 0;
  double velocity_limit_rad_s = 0;
  double rated_torque_nm = 0;  ///< motor rated torque (0x6077 is per mille of it)
  int16_t abort_connection_option =
      3;  ///< 0x6007: 0 none, 1 fault, 2 disable voltage, 3 quick stop

  std::string_view key() const { return kExoJointKeys[static_cast<std::size_t>(joint)]; }
  /// Position counts per joint radian (counts/rev x gear / 2 pi).
  double CountsPerRad() const;
  /// Joint angle (rad, model convention) -> drive position counts (rounded, saturated).
  int32_t PositionToCounts(double q_rad) const;
  double CountsToPosition(int32_t counts) const;
  /// rad/s <-> counts/s (0x606C, 0x60FF).
  int32_t VelocityToCounts(double v_rad_s) const;
  double CountsToVelocity(int32_t counts_per_s) const;
  /// Joint torque (N m, model sign) from 0x6077 (per mille of the motor's rated torque).
  double TorqueFromPerMille(int16_t per_mille) const;
  /// Software position limits 0x607D (min, max) in counts.
  std::array<int32_t, 2> LimitCounts() const;
};

enum class SensorKind : uint8_t { kInsole, kCuff };

/// One sensor node ("sensors" array); frame layouts in core/hw/sensor_frames.h.
struct SensorNodeConfig {
  SensorKind kind = SensorKind::kInsole;
  uint8_t node_id = 0;
  std::string location;  ///< insole: right_foot|left_foot; cuff: right_thigh|left_thigh|...
  int slot = 0;          ///< insole: 0 right, 1 left; cuff: ForceLeg value 0..3
  int cells = 0;         ///< insole: 4..8
  std::vector<std::array<double, 2>> cell_positions_m;  ///< foot frame (x fwd of heel, y left)
};

/// The whole file.
struct HwConfig {
  std::string source;  ///< the file it came from
  BusSettings bus;
  std::vector<DriveProfile> profiles;
  std::array<JointDriveConfig, kExoJointCount> drives;  ///< indexed by ExoJoint
  std::vector<SensorNodeConfig> sensors;

  /// The profile a drive names (validated at load, so it exists).
  const DriveProfile& ProfileOf(const JointDriveConfig& drive) const;
};

/// Reads and validates `path`. Throws HwConfigError.
HwConfig LoadHwConfig(const std::string& path);
/// Parses JSON text; `source` names it in errors. Throws HwConfigError.
HwConfig ParseHwConfig(std::string_view json, const std::string& source);
/// Parses "0x6040:00/16". Throws HwConfigError with `where` on a malformed entry.
PdoEntry ParsePdoEntry(std::string_view text, const std::string& where);

}  // namespace exo::hw
