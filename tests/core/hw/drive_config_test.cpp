// The shipped bus configuration, counts <-> rad, and load errors that name file, field, value.

#include "core/hw/drive_config.h"

#include <QFile>
#include <QtTest>
#include <numbers>

#include "core/hw/master_setup.h"

using namespace exo::hw;

namespace {

const std::string kShipped = std::string(EXO_RESOURCE_DIR) + "/hw/exo_drives.json";

std::string ShippedText() {
  QFile f(QString::fromStdString(kShipped));
  if (!f.open(QIODevice::ReadOnly)) {
    return {};
  }
  return f.readAll().toStdString();
}

}  // namespace

class DriveConfigTest : public QObject {
  Q_OBJECT

 private slots:
  void loadsShippedFile() {
    const HwConfig c = LoadHwConfig(kShipped);
    QCOMPARE(c.source, kShipped);
    QCOMPARE(c.bus.plugin, std::string("socketcan"));
    QCOMPARE(c.bus.interface, std::string("can0"));
    QCOMPARE(c.bus.master_heartbeat.count(), 100);
    QVERIFY(c.bus.consumer_timeout.count() <= 300);
    QCOMPARE(c.bus.sync_period.count(), 20000);
    QCOMPARE(c.profiles.size(), std::size_t(2));
    for (std::size_t j = 0; j < exo::kExoJointCount; ++j) {
      QCOMPARE(c.drives[j].key(), exo::kExoJointKeys[j]);  // stored by ExoJoint
      QCOMPARE(int(c.drives[j].node_id), int(j) + 1);
    }
    const DriveProfile& knee = c.ProfileOf(c.drives[2]);
    QCOMPARE(knee.name, std::string("csp_velocity_ff"));
    QCOMPARE(knee.rpdo.size(), std::size_t(2));
    QCOMPARE(knee.rpdo[0].Describe(), std::string("0x607A:00/32 0x60FF:00/32"));
    QCOMPARE(knee.tpdo[0].Describe(), std::string("0x6064:00/32 0x6041:00/16 0x6077:00/16"));
    QCOMPARE(c.sensors.size(), std::size_t(6));
    QCOMPARE(int(c.sensors[0].node_id), 0x20);
    QCOMPARE(c.sensors[0].cells, 8);
    QCOMPARE(c.sensors[0].cell_positions_m.size(), std::size_t(8));
    QCOMPARE(int(c.sensors[5].node_id), 0x25);
    QCOMPARE(c.sensors[5].slot, 3);  // left shank = ForceLeg::kLeftShank
  }

  void convertsCountsAndRadians() {
    const HwConfig c = LoadHwConfig(kShipped);
    const JointDriveConfig& rh = c.drives[0];
    const JointDriveConfig& lh = c.drives[1];
    QCOMPARE(rh.CountsPerRad(), 16384.0 * 50.0 / (2.0 * std::numbers::pi));
    QCOMPARE(rh.PositionToCounts(0.1), 13038);
    QCOMPARE(lh.PositionToCounts(0.1), -13038);  // mirrored mounting
    QVERIFY(std::abs(lh.CountsToPosition(lh.PositionToCounts(-0.734)) + 0.734) < 1e-5);
    QCOMPARE(rh.VelocityToCounts(1.0), 130380);
    QVERIFY(std::abs(lh.CountsToVelocity(-130380) - 1.0) < 1e-5);
    QCOMPARE(rh.TorqueFromPerMille(500), 20.0);  // 0.5 x 0.8 N m x 50
    QCOMPARE(lh.TorqueFromPerMille(500), -20.0);
    const auto limits = lh.LimitCounts();  // sign -1 swaps the ends
    QCOMPARE(limits[0], lh.PositionToCounts(0.5));
    QCOMPARE(limits[1], lh.PositionToCounts(-1.2));
  }

  void setupScriptCoversTheIssue() {
    const HwConfig c = LoadHwConfig(kShipped);
    const auto steps = DriveSetupSteps(c.drives[2], c.ProfileOf(c.drives[2]), c.bus);
    auto has = [&](uint16_t index, uint8_t sub, uint64_t value) {
      for (const SetupStep& s : steps) {
        uint64_t v = 0;
        for (std::size_t i = 0; i < s.data.size(); ++i) {
          v |= uint64_t(s.data[i]) << (8 * i);
        }
        if (s.write && s.index == index && s.subindex == sub && v == value) {
          return true;
        }
      }
      return false;
    };
    QVERIFY(has(0x1017, 0, 100));
    QVERIFY(has(0x1016, 1, (127u << 16) | 250u));
    QVERIFY(has(0x6007, 0, 3));
    QVERIFY(has(0x6060, 0, 8));
    QVERIFY(has(0x1400, 1, 0x80000203u));  // disabled before remapping
    QVERIFY(has(0x1600, 1, 0x607A0020u));
    QVERIFY(has(0x1600, 2, 0x60FF0020u));
    QVERIFY(has(0x1600, 0, 2));
    QVERIFY(has(0x1601, 1, 0x60400010u));
    QVERIFY(has(0x1402, 1, 0x80000403u));  // RPDO3 unused, stays disabled
    QVERIFY(has(0x1A00, 3, 0x60770010u));
    QVERIFY(has(0x1800, 2, 1));       // synchronous
    QVERIFY(has(0x1801, 1, 0x283u));  // re-enabled
    QCOMPARE(steps.front().tag, SetupTag::kDeviceType);
    QCOMPARE(steps.back().tag, SetupTag::kStatusword);
  }

  void rejectsBadFiles_data() {
    QTest::addColumn<QString>("from");
    QTest::addColumn<QString>("to");
    QTest::addColumn<QString>("message");
    QTest::newRow("gear ratio") << R"("gear_ratio": 50, "sign": -1)"
                                << R"("gear_ratio": -3, "sign": -1)"
                                << "drives[1].gear_ratio = -3: expected a number in [1, 1000]";
    QTest::newRow("consumer timeout above 300 ms")
        << R"("consumer_timeout_ms": 250)"
        << R"("consumer_timeout_ms": 400)"
        << "bus.consumer_timeout_ms = 400: expected an integer in [20, 300]";
    QTest::newRow("consumer timeout vs heartbeat")
        << R"("consumer_timeout_ms": 250)"
        << R"("consumer_timeout_ms": 120)"
        << "bus.consumer_timeout_ms = 120: expected at least 1.5 x the slower heartbeat period";
    QTest::newRow("duplicate node id") << R"("node_id": 3)"
                                       << R"("node_id": 1)"
                                       << "drives[2].node_id = 1: expected a node id not used";
    QTest::newRow("sensor uses master id") << R"("node_id": 37)"
                                           << R"("node_id": 127)"
                                           << "sensors[5].node_id = 127";
    QTest::newRow("unknown joint") << R"("joint": "right_hip")"
                                   << R"("joint": "right_hipp")"
                                   << "drives[0].joint = \"right_hipp\": expected right_hip";
    QTest::newRow("unknown profile")
        << R"("node_id": 1, "profile": "csp_standard")"
        << R"("node_id": 1, "profile": "csp_x")"
        << "drives[0].profile = \"csp_x\": expected the name of an entry of \"profiles\"";
    QTest::newRow("pdo entry size") << R"("0x6077:00/16"]])"
                                    << R"("0x6077:00/8"]])"
                                    << "profiles.csp_standard.tpdo[1][1] = \"0x6077:00/8\": "
                                       "expected one of 0x6041:00/16";
    QTest::newRow("pdo entry syntax") << R"("0x6077:00/16"]])"
                                      << R"("6077"]])"
                                      << "profiles.csp_standard.tpdo[1][1] = \"6077\": expected "
                                         "\"0xIIII:SS/BITS\"";
    QTest::newRow("rpdo object in tpdo") << R"("0x6077:00/16"]])"
                                         << R"("0x607A:00/32"]])"
                                         << "profiles.csp_standard.tpdo[1][1]";
    QTest::newRow("no statusword")
        << R"([["0x6041:00/16", "0x6064:00/32"],)"
        << R"([["0x6064:00/32"],)"
        << "profiles.csp_standard.tpdo = [[\"0x6064:00/32\"],[\"0x606C:00/32\",\"0x6077:00/16\"]]: "
           "expected PDOs that map 0x6041 statusword";
    QTest::newRow("cells vs positions") << R"("cells": 8)"
                                        << R"("cells": 6)"
                                        << "sensors[0].cell_positions_m";
    QTest::newRow("sign") << R"("sign": 1)"
                          << R"("sign": 0)"
                          << "drives[0].sign = 0: expected +1 or -1";
    QTest::newRow("limits order") << R"("position_max_rad": 0.5)"
                                  << R"("position_max_rad": -1.5)"
                                  << "drives[0].position_max_rad = -1.5: expected a value above "
                                     "position_min_rad (-1.2)";
    QTest::newRow("missing field") << R"("rated_torque_nm": 0.8, )"
                                   << ""
                                   << "drives[0].rated_torque_nm = (missing): expected a number";
    QTest::newRow("abort option")
        << R"("abort_connection_option": 3})"
        << R"("abort_connection_option": 7})"
        << "drives[0].abort_connection_option = 7: expected an integer in "
           "[0, 3]";
    QTest::newRow("cuff location") << R"("location": "left_shank")"
                                   << R"("location": "left_arm")"
                                   << "sensors[5].location = \"left_arm\": expected right_thigh";
    QTest::newRow("format") << R"("exobalance-hw/1")"
                            << R"("exobalance-hw/2")"
                            << "format = \"exobalance-hw/2\": expected \"exobalance-hw/1\"";
    QTest::newRow("not json") << R"("format")"
                              << R"(format)"
                              << "not a JSON object";
  }
  void rejectsBadFiles() {
    QFETCH(QString, from);
    QFETCH(QString, to);
    QFETCH(QString, message);
    std::string text = ShippedText();
    const std::size_t at = text.find(from.toStdString());
    QVERIFY2(at != std::string::npos, qPrintable("row does not apply: " + from));
    text.replace(at, static_cast<std::size_t>(from.toUtf8().size()), to.toStdString());
    try {
      ParseHwConfig(text, "drives.json");
      QFAIL("no error");
    } catch (const HwConfigError& e) {
      const QString what = e.what();
      QVERIFY2(what.startsWith("drives.json: "), qPrintable(what));
      QVERIFY2(what.contains(message), qPrintable(what));
    }
  }

  void missingFileNamesThePath() {
    try {
      LoadHwConfig("/nonexistent/exo_drives.json");
      QFAIL("no error");
    } catch (const HwConfigError& e) {
      QVERIFY(QString(e.what()).startsWith("/nonexistent/exo_drives.json: cannot open"));
    }
  }
};

QTEST_GUILESS_MAIN(DriveConfigTest)
#include "drive_config_test.moc"
