#include "core/hw/drive_config.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include "core/hw/drive_objects.h"
#include "core/hw/json_fields.h"

namespace exo::hw {
namespace {

using json::Fields;
using json::Show;

std::chrono::milliseconds Ms(const Fields& f, const std::string& key, int lo, int hi,
                             std::chrono::milliseconds fallback) {
  return std::chrono::milliseconds(f.Integer(key, lo, hi, fallback.count()));
}

BusSettings ParseBus(const Fields& f) {
  BusSettings b;
  b.plugin = f.String("plugin", b.plugin);
  b.interface = f.String("interface", b.interface);
  b.master_node_id = static_cast<uint8_t>(f.Integer("master_node_id", 1, 127, 127));
  b.master_heartbeat = Ms(f, "master_heartbeat_ms", 10, 1000, b.master_heartbeat);
  b.drive_heartbeat = Ms(f, "drive_heartbeat_ms", 10, 1000, b.drive_heartbeat);
  b.consumer_timeout = Ms(f, "consumer_timeout_ms", 20, 300, b.consumer_timeout);
  const auto slowest = std::max(b.master_heartbeat, b.drive_heartbeat);
  if (b.consumer_timeout < slowest + slowest / 2) {
    f.Fail(
        "consumer_timeout_ms", f.Get("consumer_timeout_ms"),
        "at least 1.5 x the slower heartbeat period (" + std::to_string(slowest.count()) + " ms)");
  }
  b.sync_period = std::chrono::microseconds(
      std::llround(1000.0 * f.Number("sync_period_ms", 1.0, 100.0, 20.0)));
  b.sdo_timeout = Ms(f, "sdo_timeout_ms", 10, 10000, b.sdo_timeout);
  b.boot_timeout = Ms(f, "boot_timeout_ms", 100, 60000, b.boot_timeout);
  b.enable_timeout = Ms(f, "enable_timeout_ms", 100, 60000, b.enable_timeout);
  return b;
}

std::vector<PdoMap> ParsePdoList(const Fields& f, const std::string& key, bool receive,
                                 const std::string& file) {
  std::vector<PdoMap> maps;
  const QJsonArray pdos = f.Array(key);
  if (pdos.size() < 1 || pdos.size() > 4) {
    f.Fail(key, f.Get(key), "1 to 4 PDOs");
  }
  for (qsizetype p = 0; p < pdos.size(); ++p) {
    const std::string where = f.Name(key) + "[" + std::to_string(p) + "]";
    if (!pdos[p].isArray() || pdos[p].toArray().isEmpty()) {
      throw HwConfigError(file + ": " + where + " = " + Show(pdos[p]) +
                          ": expected a non-empty array of \"0xIIII:SS/BITS\" entries");
    }
    PdoMap map;
    const QJsonArray entries = pdos[p].toArray();
    for (qsizetype e = 0; e < entries.size(); ++e) {
      const std::string at = where + "[" + std::to_string(e) + "]";
      const PdoEntry entry = ParsePdoEntry(entries[e].toString().toStdString(), file + ": " + at);
      const DriveObject* obj = FindDriveObject(entry.index, entry.subindex);
      if (obj == nullptr || obj->receive != receive || obj->bits != entry.bits) {
        throw HwConfigError(file + ": " + at + " = " + Show(entries[e]) + ": expected one of " +
                            DriveObjectList(receive));
      }
      if (!map.Add(entry)) {
        throw HwConfigError(file + ": " + at + " = " + Show(entries[e]) +
                            ": expected at most 64 bits per PDO");
      }
    }
    maps.push_back(map);
  }
  return maps;
}

bool Maps(const std::vector<PdoMap>& maps, uint16_t index) {
  for (const PdoMap& m : maps) {
    if (m.Find(index) >= 0) {
      return true;
    }
  }
  return false;
}

DriveProfile ParseProfile(const std::string& name, const Fields& f, const std::string& file) {
  DriveProfile p;
  p.name = name;
  p.rpdo = ParsePdoList(f, "rpdo", true, file);
  p.tpdo = ParsePdoList(f, "tpdo", false, file);
  for (uint16_t required : {kObjControlword, kObjTargetPosition}) {
    if (!Maps(p.rpdo, required)) {
      f.Fail("rpdo", f.Get("rpdo"),
             "PDOs that map " + std::string(FindDriveObject(required, 0)->name));
    }
  }
  for (uint16_t required : {kObjStatusword, kObjPositionActual}) {
    if (!Maps(p.tpdo, required)) {
      f.Fail("tpdo", f.Get("tpdo"),
             "PDOs that map " + std::string(FindDriveObject(required, 0)->name));
    }
  }
  return p;
}

JointDriveConfig ParseDrive(const Fields& f) {
  JointDriveConfig d;
  const std::string joint = f.String("joint");
  bool found = false;
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    if (kExoJointKeys[j] == joint) {
      d.joint = static_cast<ExoJoint>(j);
      found = true;
    }
  }
  if (!found) {
    f.Fail("joint", f.Get("joint"), "right_hip, left_hip, right_knee or left_knee");
  }
  d.node_id = static_cast<uint8_t>(f.Integer("node_id", 1, 127));
  d.profile = f.String("profile");
  d.encoder_counts_per_rev = static_cast<double>(f.Integer("encoder_counts_per_rev", 4, 1 << 24));
  d.gear_ratio = f.Number("gear_ratio", 1.0, 1000.0);
  d.sign = static_cast<int>(f.Integer("sign", -1, 1));
  if (d.sign == 0) {
    f.Fail("sign", f.Get("sign"), "+1 or -1");
  }
  d.zero_offset_counts = static_cast<int32_t>(
      f.Integer("zero_offset_counts", -(int64_t{1} << 30), int64_t{1} << 30, 0));
  d.position_min_rad = f.Number("position_min_rad", -3.2, 3.2);
  d.position_max_rad = f.Number("position_max_rad", -3.2, 3.2);
  if (d.position_max_rad <= d.position_min_rad) {
    f.Fail("position_max_rad", f.Get("position_max_rad"),
           "a value above position_min_rad (" + Fields::Num(d.position_min_rad) + ")");
  }
  d.velocity_limit_rad_s = f.Number("velocity_limit_rad_s", 0.01, 50.0);
  d.rated_torque_nm = f.Number("rated_torque_nm", 0.001, 100.0);
  d.abort_connection_option = static_cast<int16_t>(f.Integer("abort_connection_option", 0, 3, 3));
  // the counts of the whole range must fit the drive's 32-bit position
  const double span = std::max(std::abs(d.position_min_rad), std::abs(d.position_max_rad));
  if (std::abs(d.zero_offset_counts) + span * d.CountsPerRad() > 2.0e9) {
    f.Fail("gear_ratio", f.Get("gear_ratio"),
           "encoder_counts_per_rev x gear_ratio small enough for 32-bit positions");
  }
  return d;
}

SensorNodeConfig ParseSensor(const Fields& f, const std::string& file) {
  SensorNodeConfig s;
  const std::string kind = f.String("kind");
  s.node_id = static_cast<uint8_t>(f.Integer("node_id", 1, 127));
  s.location = f.String("location");
  if (kind == "insole") {
    s.kind = SensorKind::kInsole;
    if (s.location == "right_foot") {
      s.slot = 0;
    } else if (s.location == "left_foot") {
      s.slot = 1;
    } else {
      f.Fail("location", f.Get("location"), "right_foot or left_foot");
    }
    s.cells = static_cast<int>(f.Integer("cells", 4, 8));
    const QJsonArray pos = f.Array("cell_positions_m");
    if (pos.size() != s.cells) {
      f.Fail("cell_positions_m", f.Get("cell_positions_m"),
             std::to_string(s.cells) + " [x, y] pairs (one per cell)");
    }
    for (qsizetype i = 0; i < pos.size(); ++i) {
      const QJsonArray xy = pos[i].toArray();
      if (xy.size() != 2 || !xy[0].isDouble() || !xy[1].isDouble() ||
          std::abs(xy[0].toDouble()) > 0.4 || std::abs(xy[1].toDouble()) > 0.2) {
        throw HwConfigError(file + ": " + f.Name("cell_positions_m") + "[" + std::to_string(i) +
                            "] = " + Show(pos[i]) +
                            ": expected [x, y] in m, |x| <= 0.4, |y| <= 0.2");
      }
      s.cell_positions_m.push_back({xy[0].toDouble(), xy[1].toDouble()});
    }
  } else if (kind == "cuff") {
    s.kind = SensorKind::kCuff;
    constexpr std::string_view kSlots[] = {"right_thigh", "left_thigh", "right_shank",
                                           "left_shank"};
    s.slot = -1;
    for (int i = 0; i < 4; ++i) {
      if (s.location == kSlots[i]) {
        s.slot = i;
      }
    }
    if (s.slot < 0) {
      f.Fail("location", f.Get("location"), "right_thigh, left_thigh, right_shank or left_shank");
    }
  } else {
    f.Fail("kind", f.Get("kind"), "\"insole\" or \"cuff\"");
  }
  return s;
}

}  // namespace

const DriveProfile& HwConfig::ProfileOf(const JointDriveConfig& drive) const {
  for (const DriveProfile& p : profiles) {
    if (p.name == drive.profile) {
      return p;
    }
  }
  throw HwConfigError(source + ": no profile \"" + drive.profile + "\"");
}

PdoEntry ParsePdoEntry(std::string_view text, const std::string& where) {
  // "0xIIII:SS/BITS"
  unsigned index = 0, sub = 0, bits = 0;
  char tail = 0;
  const std::string s(text);
  if (std::sscanf(s.c_str(), "0x%4x:%2x/%u%c", &index, &sub, &bits, &tail) != 3 || bits == 0 ||
      bits > 64) {
    throw HwConfigError(where + " = \"" + s + "\": expected \"0xIIII:SS/BITS\"");
  }
  return PdoEntry{static_cast<uint16_t>(index), static_cast<uint8_t>(sub),
                  static_cast<uint8_t>(bits)};
}

HwConfig ParseHwConfig(std::string_view json, const std::string& source) {
  QJsonParseError err{};
  const QJsonDocument doc =
      QJsonDocument::fromJson(QByteArray(json.data(), static_cast<qsizetype>(json.size())), &err);
  if (err.error != QJsonParseError::NoError || !doc.isObject()) {
    throw HwConfigError(source + ": not a JSON object (" + err.errorString().toStdString() +
                        " at offset " + std::to_string(err.offset) + ")");
  }
  HwConfig cfg;
  cfg.source = source;
  const Fields root(doc.object(), "", cfg.source);
  if (root.String("format") != "exobalance-hw/1") {
    root.Fail("format", root.Get("format"), "\"exobalance-hw/1\"");
  }
  cfg.bus = ParseBus(Fields(root.Object("bus"), "bus", cfg.source));

  const QJsonObject profiles = root.Object("profiles");
  for (auto it = profiles.begin(); it != profiles.end(); ++it) {
    const std::string name = it.key().toStdString();
    if (!it.value().isObject()) {
      root.Fail("profiles." + name, it.value(), "an object");
    }
    cfg.profiles.push_back(ParseProfile(
        name, Fields(it.value().toObject(), "profiles." + name, cfg.source), cfg.source));
  }

  const QJsonArray drives = root.Array("drives");
  if (drives.size() != static_cast<qsizetype>(kExoJointCount)) {
    root.Fail("drives", root.Get("drives"), "4 drives (one per motorised joint)");
  }
  std::set<int> node_ids = {cfg.bus.master_node_id};
  std::array<bool, kExoJointCount> seen{};
  for (qsizetype i = 0; i < drives.size(); ++i) {
    const std::string path = "drives[" + std::to_string(i) + "]";
    if (!drives[i].isObject()) {
      root.Fail(path, drives[i], "an object");
    }
    const Fields f(drives[i].toObject(), path, cfg.source);
    JointDriveConfig d = ParseDrive(f);
    const auto j = static_cast<std::size_t>(d.joint);
    if (seen[j]) {
      f.Fail("joint", f.Get("joint"), "each joint exactly once");
    }
    seen[j] = true;
    if (!node_ids.insert(d.node_id).second) {
      f.Fail("node_id", f.Get("node_id"), "a node id not used by the master or another node");
    }
    bool profile_found = false;
    for (const DriveProfile& p : cfg.profiles) {
      profile_found |= p.name == d.profile;
    }
    if (!profile_found) {
      f.Fail("profile", f.Get("profile"), "the name of an entry of \"profiles\"");
    }
    cfg.drives[j] = d;
  }

  if (root.Has("sensors")) {
    const QJsonArray sensors = root.Array("sensors");
    std::set<std::pair<int, int>> used_locations;
    for (qsizetype i = 0; i < sensors.size(); ++i) {
      const std::string path = "sensors[" + std::to_string(i) + "]";
      if (!sensors[i].isObject()) {
        root.Fail(path, sensors[i], "an object");
      }
      const Fields f(sensors[i].toObject(), path, cfg.source);
      SensorNodeConfig s = ParseSensor(f, cfg.source);
      if (!node_ids.insert(s.node_id).second) {
        f.Fail("node_id", f.Get("node_id"), "a node id not used by the master or another node");
      }
      if (!used_locations.insert({static_cast<int>(s.kind), s.slot}).second) {
        f.Fail("location", f.Get("location"), "one sensor per location");
      }
      cfg.sensors.push_back(std::move(s));
    }
  }
  return cfg;
}

HwConfig LoadHwConfig(const std::string& path) {
  QFile file(QString::fromStdString(path));
  if (!file.open(QIODevice::ReadOnly)) {
    throw HwConfigError(path + ": cannot open (" + file.errorString().toStdString() + ")");
  }
  const QByteArray bytes = file.readAll();
  return ParseHwConfig(std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())),
                       path);
}

}  // namespace exo::hw
