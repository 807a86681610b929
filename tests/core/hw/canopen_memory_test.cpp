// Master <-> simulated drives and sensors on an in-memory bus with virtual time: the whole
// protocol (boot, SDO setup, CiA 402, CSP, heartbeats, 0x6007, EMCY, shutdown) deterministic
// and fast. The same scenarios over real frames on virtualcan: canopen_virtualcan_test.cpp.

#include <QtTest>
#include <cmath>
#include <cstdlib>
#include <new>

#include "core/hw/cob_id.h"
#include "core/hw/sdo_abort.h"
#include "memory_bus.h"
#include "sim_rig.h"

using namespace exo::hw;
using namespace exo::hw::test;
using namespace std::chrono_literals;
using exo::ExoJoint;
using exo::kExoJointCount;

// counting operator new: proves the control-thread API does not allocate
namespace {
thread_local bool g_counting = false;
int g_allocations = 0;
}  // namespace
void* operator new(std::size_t n) {
  if (g_counting) {
    ++g_allocations;
  }
  if (void* p = std::malloc(n == 0 ? 1 : n)) {
    return p;
  }
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

struct Rig {
  HwConfig config;
  SimNodes nodes;
  CanOpenMaster master;
  MemoryBus bus;
  QStringList events;

  explicit Rig(HwConfig c, int skip_drive = -1)
      : config(std::move(c)), nodes(config, true, skip_drive), master(config), bus(Participants()) {
    bus.Start();
  }
  std::vector<CanParticipant*> Participants() {
    std::vector<CanParticipant*> p{&master};
    for (CanParticipant* n : nodes.Participants()) {
      p.push_back(n);
    }
    return p;
  }
  bool Reach(MasterPhase phase, std::chrono::milliseconds limit = 5s) {
    const bool ok = bus.RunUntil([&] { return master.phase() == phase; }, limit);
    Drain(master, events);
    return ok;
  }
  bool Boot() {
    master.RequestBoot();
    return Reach(MasterPhase::kOperational);
  }
  DriveNode& drive(ExoJoint j) { return *nodes.drives[static_cast<std::size_t>(j)]; }
  // one control tick of the sync period: targets in, time forward
  void Tick(const std::array<double, kExoJointCount>& q) {
    master.WriteTargets(q, {});
    bus.RunFor(std::chrono::duration_cast<std::chrono::milliseconds>(config.bus.sync_period));
  }
};

}  // namespace

class CanopenMemoryTest : public QObject {
  Q_OBJECT

 private slots:
  void bootsConfiguresAndEnables() {
    Rig rig(ShippedConfig());
    QVERIFY(rig.Boot());
    QVERIFY2(Contains(rig.events, "all drives in Operation enabled"),
             qPrintable(rig.events.join("\n")));
    for (std::size_t j = 0; j < kExoJointCount; ++j) {
      const DriveNodeStatus s = rig.nodes.drives[j]->Status();
      QCOMPARE(s.state, Cia402State::kOperationEnabled);
      QCOMPARE(s.nmt, NmtState::kOperational);
      QCOMPARE(int(s.mode), 8);
      QVERIFY(s.sync_count > 0);
    }
    QCOMPARE(rig.master.DeviceName(ExoJoint::kLeftKnee),
             std::string("ExoBalance sim drive left_knee"));
    const JointActuals a = rig.master.LatestActuals();
    QVERIFY(a.AllEnabled());
    QCOMPARE(a.AnyFlags() & ~uint32_t(kDriveTargetClamped), 0u);
    // the drives now carry the profile's PDO maps, written by SDO
    auto read = rig.master.ReadSdo(3, 0x1600, 2);
    rig.bus.RunFor(20ms);
    QCOMPARE(read.get().AsUnsigned(), uint64_t(0x60FF0020));
    QVERIFY2(!Contains(rig.events, "continuing without"), "no sensor is reported missing");
    QVERIFY(
        Contains(rig.events, "insole left_foot (node 0x21): \"ExoBalance sim insole left_foot\""));
  }

  void followsCommandedPositions() {
    Rig rig(ShippedConfig());
    QVERIFY(rig.Boot());
    // 0.5 Hz sine around a stance pose, 4 s; the drive lags by its dynamics only
    const std::array<double, kExoJointCount> base = {-0.3, -0.2, 0.4, 0.3};
    double worst = 0;
    for (int k = 0; k < 200; ++k) {
      const double t = 0.02 * k;
      std::array<double, kExoJointCount> q{};
      for (std::size_t j = 0; j < kExoJointCount; ++j) {
        q[j] = base[j] * std::min(1.0, t) + 0.2 * std::sin(2 * M_PI * 0.5 * t);
      }
      rig.Tick(q);
      const JointActuals a = rig.master.LatestActuals();
      if (k > 50) {
        for (std::size_t j = 0; j < kExoJointCount; ++j) {
          worst = std::max(worst, std::abs(a.drive[j].position_rad - q[j]));
        }
      }
    }
    qInfo("max tracking error (command vs latest actual): %.4f rad", worst);
    QVERIFY2(worst < 0.08, qPrintable(QString("tracking error %1 rad").arg(worst)));
    // hold: converge onto the last target
    const std::array<double, kExoJointCount> hold = {-0.1, 0.2, 0.9, 0.05};
    for (int k = 0; k < 75; ++k) {
      rig.Tick(hold);
    }
    const JointActuals a = rig.master.LatestActuals();
    for (std::size_t j = 0; j < kExoJointCount; ++j) {
      QVERIFY2(std::abs(a.drive[j].position_rad - hold[j]) < 2e-3,
               qPrintable(QString("joint %1 at %2").arg(j).arg(a.drive[j].position_rad)));
      // the drive's own counts agree with the conversion of the configuration
      const int32_t counts = rig.nodes.drives[j]->Status().position_counts;
      QVERIFY(std::abs(rig.config.drives[j].CountsToPosition(counts) - a.drive[j].position_rad) <
              1e-3);
    }
    QVERIFY(std::abs(a.drive[0].velocity_rad_s) < 0.01);
  }

  void clampsTargetsToLimits() {
    Rig rig(ShippedConfig());
    QVERIFY(rig.Boot());
    for (int k = 0; k < 60; ++k) {
      rig.Tick({1.5, 0.0, 0.0, 0.0});  // hip max is 0.5 rad
    }
    const JointActuals a = rig.master.LatestActuals();
    QVERIFY(a.drive[0].flags & kDriveTargetClamped);
    QVERIFY(std::abs(a.drive[0].target_rad - 0.5) < 1e-4);
    QVERIFY(a.drive[0].position_rad < 0.5 + 1e-3);
  }

  void detectsDriveHeartbeatLossWithin300ms() {
    Rig rig(ShippedConfig());
    QVERIFY(rig.Boot());
    rig.drive(ExoJoint::kRightKnee).InjectFault(DriveFault::kHeartbeatLoss);
    const BusTime injected = rig.bus.now();
    QVERIFY(rig.bus.RunUntil(
        [&] { return rig.master.LatestActuals().drive[2].flags & kDriveHeartbeatLost; }, 1s));
    const auto delay =
        std::chrono::duration_cast<std::chrono::milliseconds>(rig.bus.now() - injected);
    QVERIFY2(delay <= 300ms && delay >= 150ms, qPrintable(QString::number(delay.count())));
    Drain(rig.master, rig.events);
    QVERIFY(Contains(rig.events, "fault right_knee (node 3) heartbeat lost (none for 250 ms)"));
    QCOMPARE(rig.master.LatestActuals().drive[0].flags & kDriveHeartbeatLost, 0u);
    rig.drive(ExoJoint::kRightKnee).ClearInjectedFaults();
    QVERIFY(rig.bus.RunUntil(
        [&] { return !(rig.master.LatestActuals().drive[2].flags & kDriveHeartbeatLost); }, 1s));
    Drain(rig.master, rig.events);
    QVERIFY(Contains(rig.events, "right_knee (node 3) heartbeat back"));
  }

  void masterLossAppliesAbortConnection_data() {
    QTest::addColumn<int>("option");
    QTest::addColumn<Cia402State>("reaction");
    QTest::newRow("1 fault") << 1 << Cia402State::kFault;
    QTest::newRow("2 disable voltage") << 2 << Cia402State::kSwitchOnDisabled;
    QTest::newRow("3 quick stop") << 3 << Cia402State::kQuickStopActive;
    QTest::newRow("0 no action") << 0 << Cia402State::kOperationEnabled;
  }
  void masterLossAppliesAbortConnection() {
    QFETCH(int, option);
    QFETCH(Cia402State, reaction);
    HwConfig c = ShippedConfig();
    for (JointDriveConfig& d : c.drives) {
      d.abort_connection_option = static_cast<int16_t>(option);
    }
    Rig rig(std::move(c));
    QVERIFY(rig.Boot());
    for (int k = 0; k < 25; ++k) {
      rig.Tick({0.3, 0.3, 0.6, 0.6});  // moving
    }
    rig.bus.Mute(0);  // the master crashes mid-motion
    const BusTime lost = rig.bus.now();
    QVERIFY(
        rig.bus.RunUntil([&] { return rig.drive(ExoJoint::kLeftKnee).Status().master_lost; }, 1s));
    QVERIFY(rig.bus.now() - lost <= 300ms);
    rig.bus.RunFor(1s);
    for (const auto& d : rig.nodes.drives) {
      const DriveNodeStatus s = d->Status();
      QCOMPARE(s.state, reaction);
      QCOMPARE(s.abort_reactions, 1);
      QCOMPARE(s.nmt, NmtState::kPreOperational);  // 0x1029: heartbeat event -> pre-operational
      if (option != 0) {
        QCOMPARE(s.velocity_counts_s, 0);
      }
      if (option == 1) {
        QCOMPARE(s.error_code, uint16_t(0x8130));
      }
    }
  }

  void emcyIsDecodedAndFaultReset() {
    Rig rig(ShippedConfig());
    QVERIFY(rig.Boot());
    rig.drive(ExoJoint::kLeftHip).InjectFault(DriveFault::kEmcy);
    QVERIFY(rig.bus.RunUntil(
        [&] { return rig.master.LatestActuals().drive[1].state == Cia402State::kFault; }, 1s));
    Drain(rig.master, rig.events);
    QVERIFY2(Contains(rig.events,
                      "fault left_hip (node 2) EMCY 0x2310 Continuous over-current "
                      "(generic, current)"),
             qPrintable(rig.events.join("\n")));
    QVERIFY(Contains(rig.events, "left_hip (node 2) dropped out of Operation enabled (Fault"));
    const JointActuals a = rig.master.LatestActuals();
    QVERIFY(a.drive[1].flags & kDriveEmcy);
    QVERIFY(a.drive[1].flags & kDriveFault);
    QCOMPARE(a.drive[1].error_code, uint16_t(0x2310));
    QCOMPARE(a.drive[0].state, Cia402State::kOperationEnabled);  // the others go on
    rig.master.RequestFaultReset();
    QVERIFY(rig.Reach(MasterPhase::kOperational, 2s));
    QCOMPARE(rig.drive(ExoJoint::kLeftHip).Status().state, Cia402State::kOperationEnabled);
    QCOMPARE(rig.master.LatestActuals().drive[1].flags & (kDriveEmcy | kDriveFault), 0u);
    QVERIFY(Contains(rig.events, "info left_hip (node 2) EMCY 0x0000 Error reset"));
  }

  void quickStopAndReenable() {
    Rig rig(ShippedConfig());
    QVERIFY(rig.Boot());
    for (int k = 0; k < 20; ++k) {
      rig.Tick({0.4, 0.4, 1.2, 1.2});
    }
    rig.master.RequestQuickStop();
    QVERIFY(rig.Reach(MasterPhase::kQuickStop, 100ms));
    QVERIFY(rig.bus.RunUntil(
        [&] {
          for (const auto& d : rig.nodes.drives) {
            if (d->Status().state != Cia402State::kQuickStopActive) return false;
          }
          return true;
        },
        200ms));
    QVERIFY(Contains(rig.events, "safety_reaction quick stop of all drives"));
    rig.bus.RunFor(300ms);
    for (const auto& d : rig.nodes.drives) {
      QCOMPARE(d->Status().velocity_counts_s, 0);
    }
    rig.master.RequestEnable();
    QVERIFY(rig.Reach(MasterPhase::kOperational, 1s));
  }

  void stuckJointShowsFollowingError() {
    Rig rig(ShippedConfig());
    QVERIFY(rig.Boot());
    rig.drive(ExoJoint::kRightHip).InjectFault(DriveFault::kStuckJoint);
    for (int k = 0; k < 50; ++k) {
      rig.Tick({0.3, 0.0, 0.0, 0.0});
    }
    const JointActuals a = rig.master.LatestActuals();
    QVERIFY(std::abs(a.drive[0].position_rad) < 1e-3);
    QVERIFY(a.drive[0].flags & kDriveFollowingError);
    QCOMPARE(a.drive[0].state, Cia402State::kOperationEnabled);  // no fault: the supervisor's job
  }

  void busOffDriveLosesBothWays() {
    Rig rig(ShippedConfig());
    QVERIFY(rig.Boot());
    rig.drive(ExoJoint::kRightHip).InjectFault(DriveFault::kBusOff);
    QVERIFY(rig.bus.RunUntil(
        [&] { return rig.master.LatestActuals().drive[0].flags & kDriveHeartbeatLost; }, 1s));
    rig.bus.RunFor(300ms);
    const DriveNodeStatus s = rig.drive(ExoJoint::kRightHip).Status();
    QVERIFY(s.master_lost);  // it cannot hear the master either
    QCOMPARE(s.state, Cia402State::kQuickStopActive);
    QVERIFY(rig.master.LatestActuals().drive[0].flags & kDriveStale);
  }

  void shutdownReleasesTheDrives() {
    Rig rig(ShippedConfig());
    QVERIFY(rig.Boot());
    rig.master.RequestShutdown();
    QVERIFY(rig.Reach(MasterPhase::kStopped, 3s));
    for (const auto& d : rig.nodes.drives) {
      QCOMPARE(d->Status().state, Cia402State::kSwitchOnDisabled);
      QCOMPARE(d->Status().nmt, NmtState::kPreOperational);
    }
    rig.bus.Mute(0);
    rig.bus.RunFor(1s);
    for (const auto& d : rig.nodes.drives) {
      QCOMPARE(d->Status().abort_reactions, 0);
    }
  }

  void sensorsReachTheMaster() {
    Rig rig(ShippedConfig());
    QVERIFY(rig.Boot());
    std::array<double, 8> kpa{};
    for (int c = 0; c < 8; ++c) {
      kpa[c] = 10.0 * (c + 1) + 0.04;
    }
    rig.nodes.sensors[1]->SetInsolePressures(kpa);               // left foot
    rig.nodes.sensors[4]->SetCuffForce({45.0, -1.0, -12.3}, 0);  // right shank
    rig.bus.RunFor(100ms);
    const SensorActuals s = rig.master.LatestSensors();
    QVERIFY(s.insole_valid[1] && s.cuff_valid[2]);
    QCOMPARE(s.insole[1].cells, 8);
    for (int c = 0; c < 8; ++c) {
      QCOMPARE(s.insole[1].pressure_kpa[c], 10.0 * (c + 1));
    }
    QCOMPARE(s.cuff[2].force_n[0], 45.0);
    QCOMPARE(s.cuff[2].force_n[2], -12.3);
    QCOMPARE(s.insole[0].pressure_kpa[0], 0.0);
  }

  void sdoTimeoutAndAbortMessages() {
    Rig rig(ShippedConfig());
    QVERIFY(rig.Boot());
    auto missing = rig.master.ReadSdo(9, 0x1000, 0);
    auto no_object = rig.master.ReadSdo(1, 0x2001, 0);
    auto read_only = rig.master.WriteSdo(2, 0x6041, 0, {0x0F, 0x00});
    rig.bus.RunFor(190ms);  // virtual time: the 200 ms SDO timeout has not run out yet
    QCOMPARE(missing.wait_for(0ms), std::future_status::timeout);
    rig.bus.RunFor(110ms);
    const SdoResult t = missing.get();
    QVERIFY(t.timed_out);
    QCOMPARE(QString::fromStdString(t.message),
             QString("node 9 SDO read 0x1000:00: no response within 200 ms (0x05040000 SDO "
                     "protocol timed out)"));
    const SdoResult a = no_object.get();
    QCOMPARE(a.abort_code, sdo::kAbortNoObject);
    QCOMPARE(QString::fromStdString(a.message),
             QString("node 1 SDO read 0x2001:00: aborted by server: 0x06020000 Object does not "
                     "exist in the object dictionary"));
    QCOMPARE(read_only.get().abort_code, sdo::kAbortReadOnly);
  }

  void controlThreadCallsDoNotAllocate() {
    Rig rig(ShippedConfig());
    QVERIFY(rig.Boot());
    rig.drive(ExoJoint::kLeftHip).InjectFault(DriveFault::kEmcy);  // events waiting
    rig.bus.RunFor(100ms);
    exo::SessionEvent buf[8];
    g_allocations = 0;
    g_counting = true;
    rig.master.WriteTargets({0.1, 0.1, 0.2, 0.2}, {0.0, 0.0, 0.1, 0.1});
    const JointActuals a = rig.master.LatestActuals();
    const SensorActuals s = rig.master.LatestSensors();
    const std::size_t n = rig.master.TakeEvents(buf, 8);
    rig.master.RequestQuickStop();
    const MasterPhase p = rig.master.phase();
    g_counting = false;
    QCOMPARE(g_allocations, 0);
    QVERIFY(n > 0);
    QVERIFY(a.sync_count > 0 && s.time_s > 0 && p == MasterPhase::kOperational);
    // the counter itself works
    g_counting = true;
    auto* probe = new std::vector<int>(3);
    g_counting = false;
    delete probe;
    QVERIFY(g_allocations >= 1);
  }

  void missingDriveFailsBoot() {
    HwConfig c = ShippedConfig();
    c.bus.boot_timeout = 500ms;
    Rig rig(std::move(c), /*skip_drive=*/3);
    rig.master.RequestBoot();
    QVERIFY(rig.Reach(MasterPhase::kFailed, 1s));
    QVERIFY2(Contains(rig.events, "fault CAN boot: no boot-up from left_knee (node 4)"),
             qPrintable(rig.events.join("\n")));
  }
};

QTEST_GUILESS_MAIN(CanopenMemoryTest)
#include "canopen_memory_test.moc"
