#pragma once
// The simulated exoskeleton bus of the tests: the four drives and six sensor nodes of the
// shipped configuration, plus a master, wired to whichever transport the test uses.

#include <QString>
#include <QStringList>
#include <memory>
#include <vector>

#include "core/hw/canopen_master.h"
#include "core/hw/drive_config.h"
#include "core/hw/drive_node.h"
#include "core/hw/sensor_node.h"

namespace exo::hw::test {

inline HwConfig ShippedConfig() {
  return LoadHwConfig(std::string(EXO_RESOURCE_DIR) + "/hw/exo_drives.json");
}

/// Drive and sensor simulators for a configuration.
struct SimNodes {
  std::vector<std::unique_ptr<DriveNode>> drives;  // by ExoJoint
  std::vector<std::unique_ptr<SensorNode>> sensors;

  explicit SimNodes(const HwConfig& c, bool with_sensors = true, int skip_drive = -1) {
    for (std::size_t j = 0; j < kExoJointCount; ++j) {
      if (static_cast<int>(j) == skip_drive) {
        continue;
      }
      drives.push_back(std::make_unique<DriveNode>(DriveNodeParams::FromConfig(c.drives[j])));
    }
    if (with_sensors) {
      for (const SensorNodeConfig& s : c.sensors) {
        sensors.push_back(std::make_unique<SensorNode>(s));
      }
    }
  }
  std::vector<CanParticipant*> Participants() const {
    std::vector<CanParticipant*> out;
    for (const auto& d : drives) {
      out.push_back(d.get());
    }
    for (const auto& s : sensors) {
      out.push_back(s.get());
    }
    return out;
  }
};

/// All events the master has raised so far, appended to `log`.
inline QStringList Drain(CanOpenMaster& master, QStringList& log) {
  SessionEvent buf[64];
  for (std::size_t n; (n = master.TakeEvents(buf, 64)) > 0;) {
    for (std::size_t i = 0; i < n; ++i) {
      log << QString("%1 %2").arg(
          QString::fromUtf8(EventTypeName(buf[i].type).data()),
          QString::fromUtf8(buf[i].Message().data(), static_cast<int>(buf[i].Message().size())));
    }
  }
  return log;
}

inline bool Contains(const QStringList& log, const QString& text) {
  for (const QString& s : log) {
    if (s.contains(text)) {
      return true;
    }
  }
  return false;
}

}  // namespace exo::hw::test
