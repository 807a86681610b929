// The master and the simulated drives and sensors exchanging real CAN frames through
// QCanBusDevice over Qt's virtualcan plugin (the code that opens socketcan/can0 on the clinic
// machine), each side in its own CanBus I/O thread; this thread plays the control loop.
// What happens is asserted here, not how fast: the protocol's times (SDO timeout, heartbeat
// loss within 300 ms, master loss) are asserted in virtual time in canopen_memory_test, and
// measured over virtualcan by bench/hw/can_cycle_bench. A wait's limit only ends a hang.

#include <QCanBus>
#include <QLoggingCategory>
#include <QtTest>
#include <cmath>
#include <thread>

#include "core/hw/can_bus.h"
#include "core/hw/sdo_abort.h"
#include "core/hw/sdo_client.h"
#include "sim_rig.h"
#include "virtual_can.h"

using namespace exo::hw;
using namespace exo::hw::test;
using namespace std::chrono_literals;
using exo::ExoJoint;
using exo::kExoJointCount;

namespace {

using Clock = std::chrono::steady_clock;

// polls `done` from this thread every millisecond until `limit` (a hang); returns the time it
// took, printed by the tests
template <class F>
std::optional<std::chrono::milliseconds> WaitFor(F done, std::chrono::milliseconds limit = 10s) {
  const auto start = Clock::now();
  while (Clock::now() - start < limit) {
    if (done()) {
      return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
    }
    std::this_thread::sleep_for(1ms);
  }
  return std::nullopt;
}

struct Rig {
  HwConfig config;
  SimNodes nodes;
  CanOpenMaster master;
  std::unique_ptr<CanBus> sim_bus;     // the drive simulator's interface
  std::unique_ptr<CanBus> master_bus;  // the master's interface
  QStringList events;
  long long boot_ms = 0;

  Rig(HwConfig c, const std::string& interface)
      : config(Configure(std::move(c), interface)), nodes(config), master(config) {
    CanBusOptions o = CanBusOptions::FromSettings(config.bus);
    sim_bus = std::make_unique<CanBus>(o, nodes.Participants());
    master_bus = std::make_unique<CanBus>(o, std::vector<CanParticipant*>{&master});
  }
  ~Rig() {
    master_bus.reset();  // buses stop before the participants go
    sim_bus.reset();
  }
  static HwConfig Configure(HwConfig c, const std::string& interface) {
    c.bus.plugin = "virtualcan";
    c.bus.interface = interface;
    return c;
  }
  bool Boot() {
    const auto start = Clock::now();
    master.RequestBoot();
    const bool ok = master.WaitForPhase(MasterPhase::kOperational, 5s);
    boot_ms = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start).count();
    Drain(master, events);
    return ok;
  }
  DriveNode& drive(ExoJoint j) { return *nodes.drives[static_cast<std::size_t>(j)]; }
};

}  // namespace

class CanopenVirtualcanTest : public QObject {
  Q_OBJECT

  std::string interface_;
  std::unique_ptr<CanBus> hub_;  // opened first: hosts the virtualcan TCP hub all test long

 private slots:
  void initTestCase() {
    // the plugin reports every client connection at info level
    QLoggingCategory::setFilterRules("qt.canbus.plugins.virtualcan.info=false");
    QVERIFY2(QCanBus::instance()->plugins().contains("virtualcan"), "Qt virtualcan plugin missing");
    const int port = FreeLocalPort();
    QVERIFY(port > 0);
    interface_ = VirtualCanInterface(port);
    CanBusOptions o;
    o.plugin = "virtualcan";
    o.interface = interface_;
    hub_ = std::make_unique<CanBus>(o, std::vector<CanParticipant*>{});
  }
  void cleanupTestCase() { hub_.reset(); }

  void reportsBadPluginAndInterface() {
    CanBusOptions o;
    o.plugin = "nosuchplugin";
    QVERIFY_THROWS_EXCEPTION(CanBusError, CanBus(o, {}));
    o.plugin = "virtualcan";
    o.interface = "can7";  // virtualcan has can0 and can1
    try {
      CanBus bus(o, {});
      QFAIL("no error");
    } catch (const CanBusError& e) {
      QVERIFY2(QString(e.what()).startsWith("virtualcan:can7: cannot create the device"), e.what());
    }
  }

  void bootsOverVirtualcan() {
    Rig rig(ShippedConfig(), interface_);
    QVERIFY2(rig.Boot(), qPrintable(rig.events.join("\n")));
    qInfo("boot to Operation enabled: %lld ms", rig.boot_ms);
    for (const auto& d : rig.nodes.drives) {
      QCOMPARE(d->Status().state, Cia402State::kOperationEnabled);
      QCOMPARE(int(d->Status().mode), 8);
    }
    // 0x1008 was read by segmented upload at boot (30 bytes)
    QCOMPARE(rig.master.DeviceName(ExoJoint::kRightHip),
             std::string("ExoBalance sim drive right_hip"));
    QVERIFY(rig.master.LatestActuals().AllEnabled());
    QVERIFY(rig.sim_bus->Stats().rx_frames > 100);
    QVERIFY(rig.master_bus->Stats().tx_frames > 100);
    QCOMPARE(rig.master_bus->Stats().tx_failed, uint64_t(0));
  }

  void sdoExpeditedSegmentedTimeoutAndAbort() {
    Rig rig(ShippedConfig(), interface_);
    QVERIFY(rig.Boot());
    const SdoResult type = rig.master.ReadSdo(2, 0x1000, 0).get();  // expedited
    QVERIFY2(type.ok, type.message.c_str());
    QCOMPARE(type.AsUnsigned(), uint64_t(0x00020192));
    const SdoResult name = rig.master.ReadSdo(4, 0x1008, 0).get();  // segmented
    QCOMPARE(name.AsString(), std::string("ExoBalance sim drive left_knee"));
    const std::string label = "right hip drive, clinic room 2, serial 0042";
    const std::vector<uint8_t> bytes(label.begin(), label.end());
    QVERIFY(rig.master.WriteSdo(1, 0x2000, 0, bytes).get().ok);  // segmented download
    QCOMPARE(rig.master.ReadSdo(1, 0x2000, 0).get().AsString(), label);
    QCOMPARE(rig.master.ReadSdo(3, 0x1017, 0).get().AsUnsigned(), uint64_t(100));
    QCOMPARE(rig.master.ReadSdo(3, 0x6007, 0).get().AsSigned(), int64_t(3));

    const SdoResult timeout = rig.master.ReadSdo(9, 0x1000, 0).get();  // nobody is node 9
    QVERIFY(timeout.timed_out && !timeout.ok);
    QVERIFY(QString::fromStdString(timeout.message).contains("0x05040000 SDO protocol timed out"));

    const SdoResult abort = rig.master.WriteSdo(2, 0x6060, 0, {0x03}).get();  // only CSP
    QCOMPARE(abort.abort_code, sdo::kAbortValueTooLow);
    QCOMPARE(QString::fromStdString(abort.message),
             QString("node 2 SDO write 0x6060:00: aborted by server: 0x06090032 Value of "
                     "parameter written too low (download only)"));
  }

  void followsCommandedPositionSequence() {
    Rig rig(ShippedConfig(), interface_);
    QVERIFY(rig.Boot());
    // this thread is the control loop: absolute deadlines at the SYNC period
    const auto period = rig.config.bus.sync_period;
    auto next = Clock::now();
    const std::array<double, kExoJointCount> a = {-0.4, -0.3, 0.5, 0.7};
    // the actual reported now answers a target written some SYNC periods ago (two when nothing
    // is descheduled: one period to the drive, one back). This thread and the bus threads are
    // not phase-locked, so how many is not asserted: every reported position is near one of the
    // set-points sent so far, the amplitude is reached and the last set-point is settled on;
    // exact tracking, period by period, is canopen_memory_test's (virtual time).
    std::vector<std::array<double, kExoJointCount>> sent;
    double worst = 0;
    std::array<double, kExoJointCount> extreme{};
    const int ticks = 150;  // 3 s: 0 -> a -> 0 -> a
    for (int k = 0; k < ticks; ++k) {
      const double t = k * std::chrono::duration<double>(period).count();
      std::array<double, kExoJointCount> q{}, qd{};
      for (std::size_t j = 0; j < kExoJointCount; ++j) {
        q[j] = a[j] * 0.5 * (1 - std::cos(M_PI * t));
        qd[j] = a[j] * 0.5 * M_PI * std::sin(M_PI * t);
      }
      rig.master.WriteTargets(q, qd);
      sent.push_back(q);
      const JointActuals now = rig.master.LatestActuals();
      for (std::size_t j = 0; j < kExoJointCount; ++j) {
        if (std::abs(now.drive[j].position_rad) > std::abs(extreme[j])) {
          extreme[j] = now.drive[j].position_rad;
        }
        if (k <= 50) continue;
        double e = 1e9;
        for (const auto& earlier : sent) {
          e = std::min(e, std::abs(now.drive[j].position_rad - earlier[j]));
        }
        worst = std::max(worst, e);
      }
      next += period;
      std::this_thread::sleep_until(next);
    }
    qInfo("max tracking error over virtualcan: %.4f rad (peak speed 1.1 rad/s)", worst);
    QVERIFY2(worst < 0.05, qPrintable(QString("tracking error %1 rad").arg(worst)));
    for (std::size_t j = 0; j < kExoJointCount; ++j) {
      QVERIFY2(extreme[j] / a[j] > 0.9,
               qPrintable(QString("joint %1 reached %2").arg(j).arg(extreme[j])));
    }
    // hold the last set-point: the drives echo it (under load the echo of the last PDO may
    // still be on its way when the loop ends) and settle on it
    const auto last_set_point = [&](std::size_t j) { return a[j] * 0.5 * (1 - std::cos(M_PI * 2.98)); };
    const auto settled = WaitFor(
        [&] {
          const JointActuals s = rig.master.LatestActuals();
          for (std::size_t j = 0; j < kExoJointCount; ++j) {
            if (std::abs(s.drive[j].target_rad - last_set_point(j)) > 1e-3 ||
                std::abs(s.drive[j].position_rad - s.drive[j].target_rad) > 2e-3) {
              return false;
            }
          }
          return true;
        });
    QVERIFY2(settled, "the drives did not echo and settle on the last set-point");
    QCOMPARE(rig.master.LatestActuals().AnyFlags() & ~uint32_t(kDriveNotEnabled), 0u);
  }

  void detectsDriveHeartbeatLoss() {
    Rig rig(ShippedConfig(), interface_);
    QVERIFY(rig.Boot());
    rig.drive(ExoJoint::kLeftKnee).InjectFault(DriveFault::kHeartbeatLoss);
    const auto took =
        WaitFor([&] { return rig.master.LatestActuals().drive[3].flags & kDriveHeartbeatLost; });
    QVERIFY(took);
    qInfo("drive heartbeat loss detected %lld ms after it stopped",
          static_cast<long long>(took->count()));
    Drain(rig.master, rig.events);
    QVERIFY(Contains(rig.events, "left_knee (node 4) heartbeat lost"));
    QVERIFY(rig.master.LatestActuals().drive[0].flags == 0);  // only that one
  }

  void masterLossMakesDrivesQuickStop() {
    Rig rig(ShippedConfig(), interface_);
    QVERIFY(rig.Boot());
    for (int k = 0; k < 10; ++k) {
      rig.master.WriteTargets({0.3, 0.3, 0.9, 0.9}, {});
      std::this_thread::sleep_for(20ms);
    }
    rig.master_bus.reset();  // the master's process dies: no heartbeat, no SYNC, no set-point
    const auto took = WaitFor(
        [&] {
          for (const auto& d : rig.nodes.drives) {
            if (d->Status().state != Cia402State::kQuickStopActive) {
              return false;
            }
          }
          return true;
        });
    QVERIFY(took);
    qInfo("drives in quick stop %lld ms after the master died",
          static_cast<long long>(took->count()));
    QVERIFY(WaitFor([&] { return rig.drive(ExoJoint::kRightKnee).Status().velocity_counts_s == 0; }));
    for (const auto& d : rig.nodes.drives) {
      QVERIFY(d->Status().master_lost);
      QCOMPARE(d->Status().abort_reactions, 1);
    }
  }

  void emcyDecodedOverTheBus() {
    Rig rig(ShippedConfig(), interface_);
    QVERIFY(rig.Boot());
    rig.drive(ExoJoint::kRightKnee).InjectFault(DriveFault::kEmcy);
    QVERIFY(WaitFor([&] { return rig.master.LatestActuals().drive[2].flags & kDriveEmcy; }));
    QVERIFY(WaitFor(
        [&] { return rig.master.LatestActuals().drive[2].state == Cia402State::kFault; }));
    Drain(rig.master, rig.events);
    QVERIFY2(Contains(rig.events, "right_knee (node 3) EMCY 0x2310 Continuous over-current"),
             qPrintable(rig.events.join("\n")));
    QCOMPARE(rig.master.LatestActuals().drive[2].error_code, uint16_t(0x2310));
    rig.master.RequestFaultReset();
    QVERIFY(WaitFor(
        [&] {
          return rig.drive(ExoJoint::kRightKnee).Status().state == Cia402State::kOperationEnabled &&
                 rig.master.phase() == MasterPhase::kOperational;
        }));
    QCOMPARE(rig.master.LatestActuals().drive[2].flags & (kDriveEmcy | kDriveFault), 0u);
  }

  void sensorFramesOverTheBus() {
    Rig rig(ShippedConfig(), interface_);
    QVERIFY(rig.Boot());
    std::array<double, 8> kpa{};
    for (int c = 0; c < 8; ++c) {
      kpa[c] = 55.5 + c;
    }
    rig.nodes.sensors[0]->SetInsolePressures(kpa);
    rig.nodes.sensors[2]->SetCuffForce({-120.0, 0.0, 33.3}, kCuffOverload);
    QVERIFY(WaitFor(
        [&] {
          const SensorActuals s = rig.master.LatestSensors();
          return s.insole[0].pressure_kpa[7] == 62.5 && s.cuff[0].force_n[0] == -120.0;
        }));
    const SensorActuals s = rig.master.LatestSensors();
    QCOMPARE(s.cuff[0].status, uint8_t(kCuffOverload));
    QCOMPARE(s.cuff[0].force_n[2], 33.3);
  }

  void orderlyShutdown() {
    Rig rig(ShippedConfig(), interface_);
    QVERIFY(rig.Boot());
    rig.master.RequestShutdown();
    QVERIFY(rig.master.WaitForPhase(MasterPhase::kStopped, 3s));
    QVERIFY(WaitFor(
        [&] { return rig.drive(ExoJoint::kLeftHip).Status().nmt == NmtState::kPreOperational; }));
    rig.master_bus.reset();
    std::this_thread::sleep_for(400ms);
    for (const auto& d : rig.nodes.drives) {
      QCOMPARE(d->Status().abort_reactions, 0);  // released: no reaction to the master leaving
      QCOMPARE(d->Status().state, Cia402State::kSwitchOnDisabled);
    }
  }
};

QTEST_GUILESS_MAIN(CanopenVirtualcanTest)
#include "canopen_virtualcan_test.moc"
