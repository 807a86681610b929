// CanBackend (the exo::Backend over CAN) against the simulated drives and sensor nodes, with
// real frames over Qt's virtualcan plugin: connect (boot + enable) and its errors, Read/Apply
// round trip in joint units and counts, sensors to CoP / support polygon / interaction force,
// each injected drive fault through the SessionRunner's safety chain to a quick stop, and
// malformed or unexpected frames counted and ignored. This thread is the control thread.

#include "core/hw/can_backend.h"

#include <QLoggingCategory>
#include <QtTest>
#include <cmath>
#include <deque>
#include <mutex>
#include <thread>

#include "core/control/controller.h"
#include "core/hw/cob_id.h"
#include "core/hw/sdo_abort.h"
#include "core/hw/sdo_codec.h"
#include "core/session/session_runner.h"
#include "sim_rig.h"
#include "virtual_can.h"

using namespace exo::hw;
using namespace exo::hw::test;
using namespace std::chrono_literals;
using exo::BackendStatus;
using exo::EventType;
using exo::ExoJoint;
using exo::kExoJointCount;
using exo::kExoJointIndex;

// counting operator new: proves the control-thread calls do not allocate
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

using Clock = std::chrono::steady_clock;

std::shared_ptr<const exo::ReferenceGait> Gait() {
  static auto gait = std::make_shared<const exo::ReferenceGait>(exo::ReferenceGait::LoadDeepMimic(
      std::string(EXO_RESOURCE_DIR) + "/gait/humanoid3d_walk.txt"));
  return gait;
}

HwConfig Configure(HwConfig c, const std::string& interface) {
  c.bus.plugin = "virtualcan";
  c.bus.interface = interface;
  return c;
}

// a drive whose SDO server refuses to write `index` (abort `code`), otherwise the simulator
class RefusingDrive final : public CanParticipant {
 public:
  RefusingDrive(DriveNode& inner, uint16_t index, uint32_t code)
      : inner_(inner), index_(index), code_(code) {}
  void OnStart(BusTime now, CanFrameSink& out) override { inner_.OnStart(now, out); }
  void Poll(BusTime now, CanFrameSink& out) override { inner_.Poll(now, out); }
  void OnFrame(const CanFrame& f, BusTime now, CanFrameSink& out) override {
    if (f.id == SdoRxCobId(inner_.node_id()) && f.len == 8 && (f.data[0] >> 5) == 1 &&
        GetU16(&f.data[1]) == index_) {
      out.Send(sdo::Abort(SdoTxCobId(inner_.node_id()), index_, f.data[3], code_));
      return;
    }
    inner_.OnFrame(f, now, out);
  }

 private:
  DriveNode& inner_;
  uint16_t index_;
  uint32_t code_;
};

// sends the frames queued from the test thread at its next poll
class FrameInjector final : public CanParticipant {
 public:
  void Queue(const CanFrame& f) {
    std::lock_guard lock(mutex_);
    queue_.push_back(f);
  }
  std::size_t Pending() {
    std::lock_guard lock(mutex_);
    return queue_.size();
  }
  void OnStart(BusTime, CanFrameSink&) override {}
  void OnFrame(const CanFrame&, BusTime, CanFrameSink&) override {}
  void Poll(BusTime, CanFrameSink& out) override {
    std::lock_guard lock(mutex_);
    for (int i = 0; i < 20 && !queue_.empty(); ++i) {  // a burst, then the bus breathes
      out.Send(queue_.front());
      queue_.pop_front();
    }
  }

 private:
  std::mutex mutex_;
  std::deque<CanFrame> queue_;
};

// what the session recorded
class RecordingSink final : public exo::SampleSink {
 public:
  RecordingSink() {
    samples.reserve(4000);
    events.reserve(256);
  }
  bool PushSample(const exo::Sample& s) noexcept override {
    if (samples.size() < samples.capacity()) samples.push_back(s);
    return true;
  }
  bool PushEvent(const exo::SessionEvent& e) noexcept override {
    if (events.size() < events.capacity()) events.push_back(e);
    return true;
  }
  const exo::SessionEvent* Find(EventType type, const char* text) const {
    for (const auto& e : events) {
      if (e.type == type && e.Message().find(text) != std::string_view::npos) return &e;
    }
    return nullptr;
  }
  QString Dump() const {
    QString s;
    for (const auto& e : events) {
      s += QString("%1 s %2 [%3] %4\n")
               .arg(e.time_s, 0, 'f', 3)
               .arg(QString::fromUtf8(exo::EventTypeName(e.type).data()))
               .arg(e.code)
               .arg(QString::fromUtf8(e.Message().data(), int(e.Message().size())));
    }
    return s;
  }
  std::vector<exo::Sample> samples;
  std::vector<exo::SessionEvent> events;
};

// the drives start at the reference pose of phase 0 when `at_reference` (a session's first
// command is the reference there; elsewhere it would be a step the drives take at full speed)
SimNodes MakeNodes(const HwConfig& c, bool at_reference) {
  SimNodes nodes(c);
  if (at_reference) {
    const exo::GaitState g = Gait()->At(0);
    for (std::size_t j = 0; j < kExoJointCount; ++j) {
      DriveNodeParams p = DriveNodeParams::FromConfig(c.drives[j]);
      p.initial_position_counts = c.drives[j].PositionToCounts(g.q[kExoJointIndex[j]]);
      nodes.drives[j] = std::make_unique<DriveNode>(p);
    }
  }
  return nodes;
}

struct Rig {
  HwConfig config;
  SimNodes nodes;
  std::unique_ptr<CanBus> sim_bus;
  std::unique_ptr<CanBackend> backend;

  Rig(const std::string& interface, exo::hw::CanBackendOptions o = {}, HwConfig c = ShippedConfig(),
      bool with_drives = true)
      : config(Configure(std::move(c), interface)), nodes(MakeNodes(config, o.gait != nullptr)) {
    if (with_drives) {
      sim_bus =
          std::make_unique<CanBus>(CanBusOptions::FromSettings(config.bus), nodes.Participants());
    }
    backend = std::make_unique<CanBackend>(config, o);
  }
  ~Rig() {
    backend.reset();  // the master's bus first, then the simulators'
    sim_bus.reset();
  }
  DriveNode& drive(ExoJoint j) { return *nodes.drives[static_cast<std::size_t>(j)]; }
  SensorNode& sensor(int i) { return *nodes.sensors[static_cast<std::size_t>(i)]; }
};

// ticks Read + Apply(targets) on absolute deadlines for `ticks` control periods
void Tick(CanBackend& b, const exo::JointTargets& t, int ticks, exo::RobotState* s) {
  auto next = Clock::now();
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(b.ControlPeriod()));
  for (int k = 0; k < ticks; ++k) {
    b.Read(s);
    b.Apply(t);
    next += period;
    std::this_thread::sleep_until(next);
  }
}

std::vector<exo::SessionEvent> Drain(CanBackend& b) {
  std::vector<exo::SessionEvent> out;
  exo::SessionEvent buf[32];
  for (std::size_t n; (n = b.TakeEvents(buf, 32)) > 0;) out.insert(out.end(), buf, buf + n);
  return out;
}

bool Has(const std::vector<exo::SessionEvent>& events, EventType type, const char* text) {
  for (const auto& e : events) {
    if (e.type == type && e.Message().find(text) != std::string_view::npos) return true;
  }
  return false;
}

}  // namespace

class CanBackendTest : public QObject {
  Q_OBJECT

  std::string interface_;
  std::unique_ptr<CanBus> hub_;  // opened first: hosts the virtualcan TCP hub all test long

 private slots:
  void initTestCase() {
    QLoggingCategory::setFilterRules("qt.canbus.plugins.virtualcan.info=false");
    const int port = FreeLocalPort();
    QVERIFY(port > 0);
    interface_ = VirtualCanInterface(port);
    CanBusOptions o;
    o.plugin = "virtualcan";
    o.interface = interface_;
    hub_ = std::make_unique<CanBus>(o, std::vector<CanParticipant*>{});
  }
  void cleanupTestCase() { hub_.reset(); }

  void refusesAControlPeriodThatIsNoMultipleOfSync() {
    CanBackendOptions o;
    o.control_period_s = 0.03;  // SYNC is 20 ms
    try {
      CanBackend b(Configure(ShippedConfig(), interface_), o);
      QFAIL("no error");
    } catch (const CanBackendError& e) {
      QVERIFY2(QString(e.what()).contains("whole multiple"), e.what());
      QVERIFY2(QString(e.what()).contains("exo_drives.json"), e.what());
    }
    o.control_period_s = 0.04;
    CanBackend two_syncs(Configure(ShippedConfig(), interface_), o);
    QCOMPARE(two_syncs.ControlPeriod(), 0.04);
    QCOMPARE(two_syncs.Name(), std::string_view("hardware"));
    QVERIFY(!two_syncs.SimulatesTime());
  }

  void connectBootsAndEnablesFourDrives() {
    Rig rig(interface_);
    const auto start = Clock::now();
    rig.backend->Connect();
    qInfo("Connect (boot, SDO configuration, enable): %lld ms",
          static_cast<long long>((Clock::now() - start) / 1ms));
    QCOMPARE(rig.backend->Master().phase(), MasterPhase::kOperational);
    for (const auto& d : rig.nodes.drives) {
      QCOMPARE(d->Status().state, Cia402State::kOperationEnabled);
      QCOMPARE(int(d->Status().mode), 8);  // CSP
    }
    const std::vector<exo::SessionEvent> log = rig.backend->TakeSetupLog();
    QVERIFY(Has(log, EventType::kInfo, "all drives in Operation enabled"));
    QVERIFY(Has(log, EventType::kInfo, "\"ExoBalance sim drive left_knee\""));
    QCOMPARE(rig.backend->Describe(), "virtualcan:" + interface_);
    exo::RobotState s;
    QCOMPARE(rig.backend->Read(&s), BackendStatus::kOk);
    const exo::BackendHealth h = rig.backend->Health();
    QVERIFY(!h.heartbeat_lost && !h.emcy && !h.bus_error);
    QVERIFY(rig.backend->Shutdown());
    QCOMPARE(rig.backend->Master().phase(), MasterPhase::kStopped);
    QTRY_COMPARE_WITH_TIMEOUT(rig.drive(ExoJoint::kLeftHip).Status().state,
                              Cia402State::kSwitchOnDisabled, 1000);
  }

  void connectNamesMissingDrives() {
    HwConfig c = ShippedConfig();
    c.bus.boot_timeout = 300ms;
    Rig rig(interface_, {}, c, /*with_drives=*/false);
    try {
      rig.backend->Connect(2s);
      QFAIL("no error");
    } catch (const CanBackendError& e) {
      const QString m = e.what();
      QVERIFY2(m.startsWith(QString::fromStdString("virtualcan:" + interface_)), e.what());
      QVERIFY2(m.contains("did not become operational"), e.what());
      QVERIFY2(m.contains("no boot-up from right_hip (node 1), left_hip (node 2)"), e.what());
    }
  }

  void connectReportsSdoAbort() {
    // node 3 refuses the mode of operation: the master's setup ends with the abort text
    HwConfig c = Configure(ShippedConfig(), interface_);
    SimNodes nodes(c);
    RefusingDrive refusing(*nodes.drives[2], 0x6060, sdo::kAbortValueRange);
    std::vector<CanParticipant*> parts = nodes.Participants();
    parts[2] = &refusing;
    CanBus sim_bus(CanBusOptions::FromSettings(c.bus), parts);
    CanBackend backend(c, {});
    try {
      backend.Connect(5s);
      QFAIL("no error");
    } catch (const CanBackendError& e) {
      const QString m = e.what();
      QVERIFY2(m.contains("master phase 'failed'"), e.what());
      QVERIFY2(m.contains("right_knee (node 3) setup: node 3 SDO write 0x6060:00: aborted by "
                          "server: 0x06090030"),
               e.what());
    }
  }

  void readApplyRoundTripInJointUnitsAndCounts() {
    Rig rig(interface_);
    rig.backend->Connect();
    exo::JointTargets t;
    // right hip, left hip (sign -1), right knee, left knee (sign -1)
    const std::array<double, kExoJointCount> q = {-0.3, -0.2, 0.6, 0.4};
    for (std::size_t e = 0; e < kExoJointCount; ++e) t.q[kExoJointIndex[e]] = q[e];
    exo::RobotState s;
    // the supervisor would rate-limit; here the drives' own limits shape the move
    Tick(*rig.backend, t, 75, &s);  // 1.5 s
    // counts = zero + sign x q x counts/rev x gear / 2 pi (hips 16384 x 50, knees 4096 x 80)
    QCOMPARE(rig.drive(ExoJoint::kRightHip).Status().target_counts, -39114);
    QCOMPARE(rig.drive(ExoJoint::kLeftHip).Status().target_counts, 26076);
    QCOMPARE(rig.drive(ExoJoint::kRightKnee).Status().target_counts, 31291);
    QCOMPARE(rig.drive(ExoJoint::kLeftKnee).Status().target_counts, -20861);
    QCOMPARE(rig.backend->Read(&s), BackendStatus::kOk);
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      QVERIFY2(
          std::abs(s.q[kExoJointIndex[e]] - q[e]) < 2e-4,
          qPrintable(QString("joint %1: %2 vs %3").arg(e).arg(s.q[kExoJointIndex[e]]).arg(q[e])));
      QVERIFY(std::abs(s.qd[kExoJointIndex[e]]) < 0.01);
    }
    // the wearer's joints come from the reference when a gait is given, else stay zero
    QCOMPARE(s.q[0], 0.0);
    QVERIFY(s.time_s > 1.4 && s.time_s < 2.5);

    // insoles -> CoP in the ground frame under the pelvis, from the leg model (hand computed)
    std::array<double, 8> kpa{};
    kpa[0] = 100;  // right cell 1 at (0.02, 0.015) of the insole
    kpa[3] = 300;  // right cell 4 at (0.17, 0.03)
    rig.sensor(0).SetInsolePressures(kpa);
    rig.sensor(3).SetCuffForce({0, 0, 0});
    rig.sensor(4).SetCuffForce({-30.0, 0.0, 12.0});  // right shank
    Tick(*rig.backend, t, 5, &s);
    const double hip = s.q[kExoJointIndex[0]], knee = s.q[kExoJointIndex[2]];  // as measured
    QVERIFY(std::abs(hip + 0.3) < 2e-4 && std::abs(knee - 0.6) < 2e-4);
    const double ankle_x = -0.421546 * std::sin(hip) - 0.40987 * std::sin(hip + knee);
    const double heel_x = s.pelvis_pos.x() + ankle_x - 0.0435;
    QVERIFY2(std::abs(s.cop.x() - (heel_x + (100 * 0.02 + 300 * 0.17) / 400)) < 1e-6,
             qPrintable(QString("cop x %1").arg(s.cop.x())));
    QVERIFY(std::abs(s.cop.y() - (-0.084887 + (100 * 0.015 + 300 * 0.03) / 400)) < 1e-6);
    QCOMPARE(s.zmp, s.cop);              // no IMU: the CoP stands in
    QCOMPARE(int(s.support.size()), 2);  // two loaded cells: a segment, no area
    QVERIFY(!s.zmp_inside);
    QVERIFY(std::isinf(s.zmp_support_scale));
    // Table 11 (core/geometry/sole_support.h): only the right insole carries load, so its
    // outline, the hull of its eight cells, is the domain. Cells 1 and 4 are neighbours on
    // that hull, so their CoP lies on its edge: scale 1, inside the 100 % domain only
    QVERIFY2(std::abs(s.cop_support_scale - 1.0) < 1e-9, qPrintable(QString::number(s.cop_support_scale)));
    const double pelvis_z = 0.421546 * std::cos(hip) + 0.40987 * std::cos(hip + knee) + 0.05;
    QVERIFY(std::abs(s.pelvis_pos.z() - pelvis_z) < 1e-6);
    // b: the XCoM (pelvis odometry, y = 0) lies a few cm beside the right insole's segment,
    // within the capture distance 0.88 m · e^{-0.2 s · √(g / pelvis height)}
    const double capture_distance = 0.88 * std::exp(-0.2 * std::sqrt(9.81 / pelvis_z));
    QVERIFY2(s.xcom_margin_m < 0 && s.xcom_margin_m > -capture_distance, qPrintable(QString::number(s.xcom_margin_m)));
    QVERIFY(s.balanced);
    // cuff -> interaction force in the segment's joint frame
    QCOMPARE(s.force_leg, exo::ForceLeg::kRightShank);
    QCOMPARE(s.force_local.x(), -30.0);
    QCOMPARE(s.force_local.z(), 12.0);
    QVERIFY(std::abs(s.force_n - std::hypot(30.0, 12.0)) < 1e-9);
    QCOMPARE(s.force_f_max, 65.0);
    QVERIFY(s.perturbed);
    const std::vector<exo::SessionEvent> ev = Drain(*rig.backend);
    QVERIFY(
        Has(ev, EventType::kPerturbationStart, "interaction force 32 N on the right shank cuff"));

    // the whole right insole loaded: an area, the CoP inside it, b = 1 after the debounce
    kpa.fill(50);
    rig.sensor(0).SetInsolePressures(kpa);
    rig.sensor(4).SetCuffForce({0, 0, 0});
    Tick(*rig.backend, t, 5, &s);
    QVERIFY(s.support.size() >= 4);
    QVERIFY(s.zmp_inside);
    QVERIFY(s.balanced);
    QVERIFY(s.zmp_margin_m > 0.005);
    QVERIFY(s.zmp_support_scale < 0.5);
    QCOMPARE(s.force_leg, exo::ForceLeg::kNone);
    QVERIFY(Has(Drain(*rig.backend), EventType::kPerturbationEnd, "below f_min"));

    // no insole loaded: nothing to step from, b = 0 after the debounce
    kpa.fill(0);
    rig.sensor(0).SetInsolePressures(kpa);
    Tick(*rig.backend, t, 5, &s);
    QCOMPARE(int(s.support.size()), 0);
    QVERIFY(!s.balanced && !s.zmp_inside);

    // the control-thread calls do not allocate
    g_allocations = 0;
    g_counting = true;
    exo::SessionEvent buf[8];
    for (int k = 0; k < 50; ++k) {
      rig.backend->Read(&s);
      rig.backend->Apply(t);
      (void)rig.backend->Health();
      rig.backend->TakeEvents(buf, 8);
    }
    g_counting = false;
    QCOMPARE(g_allocations, 0);
  }

  void wearerJointsFollowTheReference() {
    CanBackendOptions o;
    o.gait = Gait();
    o.start_phase = 0.25;
    Rig rig(interface_, o);
    rig.backend->Connect();
    exo::RobotState s;
    rig.backend->Read(&s);
    const exo::GaitState g = Gait()->At(0.25 + s.time_s / Gait()->CycleDuration());
    QVERIFY(std::abs(s.q[0] - g.q[0]) < 1e-9);  // chest_x: the reference
    // right hip: measured (the drive stands at the phase-0 pose), not the phase-0.25 reference
    QVERIFY(std::abs(s.q[kExoJointIndex[0]] - Gait()->At(0).q[kExoJointIndex[0]]) < 1e-4);
    QVERIFY(std::abs(s.q[kExoJointIndex[0]] - g.q[kExoJointIndex[0]]) > 1e-3);
  }

  void faultLeadsToQuickStopAndEvent_data() {
    QTest::addColumn<QString>("fault");
    QTest::addColumn<int>("joint");
    QTest::addColumn<int>("safety_code");  // -1: Read() reports the fault (no Health flag)
    QTest::addColumn<QString>("detail");
    QTest::newRow("heartbeat-loss") << "heartbeat-loss" << 3 << int(exo::kSafetyHeartbeat)
                                    << "left_knee (node 4) heartbeat lost";
    QTest::newRow("emcy") << "emcy" << 2 << int(exo::kSafetyEmcy)
                          << "right_knee (node 3) EMCY 0x2310 Continuous over-current";
    QTest::newRow("bus-off") << "bus-off" << 0 << int(exo::kSafetyBus)
                             << "right_hip (node 1) silent on the bus";
    QTest::newRow("stuck-joint") << "stuck-joint" << 1 << -1
                                 << "left_hip (node 2) does not follow its command";
  }

  void faultLeadsToQuickStopAndEvent() {
    QFETCH(QString, fault);
    QFETCH(int, joint);
    QFETCH(int, safety_code);
    QFETCH(QString, detail);
    CanBackendOptions o;
    o.gait = Gait();
    Rig rig(interface_, o);
    rig.backend->Connect();
    exo::SessionConfig sc;
    sc.duration_s = 6;
    sc.realtime = true;
    exo::ReferenceWearer wearer;
    exo::PositionController controller;
    RecordingSink sink;
    exo::SessionRunner runner(sc, *rig.backend, wearer, controller, Gait(), {&sink}, nullptr);
    const DriveFault kind = *ParseDriveFault(fault.toStdString());
    double injected_s = -1;
    std::thread injector([&] {
      while (rig.backend->SessionTimeNow() < 1.0) std::this_thread::sleep_for(1ms);
      rig.drive(static_cast<ExoJoint>(joint)).InjectFault(kind);
      injected_s = rig.backend->SessionTimeNow();
    });
    const exo::SessionOutcome outcome = runner.Run();
    const double returned_s = rig.backend->SessionTimeNow();
    injector.join();
    // the drives that still hear the master are in quick stop two SYNC periods after the hold
    const double sync = std::chrono::duration<double>(rig.config.bus.sync_period).count();
    const bool silent_or_faulty = kind == DriveFault::kBusOff || kind == DriveFault::kEmcy;
    double quick_stop_s = -1;
    for (int i = 0; i < 1000 && quick_stop_s < 0; ++i) {
      bool all = true;
      for (std::size_t j = 0; j < kExoJointCount; ++j) {
        if (silent_or_faulty && static_cast<int>(j) == joint) continue;
        all &= rig.nodes.drives[j]->Status().state == Cia402State::kQuickStopActive;
      }
      if (all)
        quick_stop_s = rig.backend->SessionTimeNow();
      else
        std::this_thread::sleep_for(1ms);
    }
    for (const exo::SessionEvent& e : Drain(*rig.backend)) sink.PushEvent(e);
    QCOMPARE(outcome, exo::SessionOutcome::kFault);
    const exo::hw::CanReactionTimes rt = rig.backend->ReactionTimes();
    const exo::SessionEvent* detail_event =
        sink.Find(EventType::kFault, detail.toStdString().c_str());
    QVERIFY2(detail_event != nullptr, qPrintable(sink.Dump()));
    if (safety_code >= 0) {
      bool found = false;
      for (const auto& e : sink.events) {
        found |= e.type == EventType::kSafetyReaction && e.code == safety_code;
      }
      QVERIFY2(found, qPrintable(sink.Dump()));
    } else {
      QVERIFY2(sink.Find(EventType::kFault, "backend fault"), qPrintable(sink.Dump()));
    }
    QVERIFY(sink.Find(EventType::kSafetyReaction, "quick stop of all drives"));
    QVERIFY(rt.condition_seen_s > 0 && rt.hold_s >= rt.condition_seen_s);
    QVERIFY(quick_stop_s > 0);
    const double period = rig.backend->ControlPeriod();
    // detection: by the master (its event) or by the backend's own check (seen in Read)
    const double detected_s = std::min(detail_event->time_s, rt.condition_seen_s);
    qInfo(
        "%s: injected %.3f s, detected %.0f ms later, seen by the control tick %.1f ms after "
        "detection, hold %.2f ms after that, drives in quick stop %.1f ms after the hold "
        "(runner returned %.1f ms after the hold)",
        qPrintable(fault), injected_s, 1000 * (detected_s - injected_s),
        1000 * (rt.condition_seen_s - detected_s), 1000 * (rt.hold_s - rt.condition_seen_s),
        1000 * (quick_stop_s - rt.hold_s), 1000 * (returned_s - rt.hold_s));
    if (kind == DriveFault::kHeartbeatLoss) {
      QVERIFY2(detected_s - injected_s <= 0.300,
               qPrintable(QString::number(detected_s - injected_s)));
    }
    // the reaction in the tick that sees the condition, within one control period of detection
    // (a few ms of slack: this machine is shared and the tick is not phase-locked to the bus)
    QVERIFY2(rt.condition_seen_s - detected_s <= period + 0.010,
             qPrintable(QString::number(rt.condition_seen_s - detected_s)));
    QVERIFY(rt.hold_s - rt.condition_seen_s <= 0.002);
    QVERIFY2(quick_stop_s - rt.hold_s <= 2 * sync + 0.030,
             qPrintable(QString::number(quick_stop_s - rt.hold_s)));
    // the last recorded sample is the fault tick, flagged as held by the supervisor or fault
    QVERIFY(!sink.samples.empty());
    QVERIFY(sink.samples.back().time_s >= rt.condition_seen_s - 1e-9);
  }

  void malformedFramesAreCountedAndIgnored() {
    CanBackendOptions o;
    o.gait = Gait();
    Rig rig(interface_, o);
    rig.backend->Connect();
    FrameInjector injector;
    CanBus rogue_bus(CanBusOptions::FromSettings(rig.config.bus), {&injector});
    uint64_t expected = 0;
    const auto queue = [&](const CanFrame& f, bool counted = true) {
      injector.Queue(f);
      expected += counted ? 1 : 0;
    };
    queue(CanFrame::Make(0x123, {1, 2, 3, 4, 5, 6, 7, 8}));      // unknown COB-ID
    queue(CanFrame::Make(TpdoCobId(0, 1), {0x37, 0x16, 0x99}));  // TPDO1 too short
    queue(CanFrame::Make(TpdoCobId(3, 1), {1, 2}));              // TPDO4: not mapped
    queue(CanFrame::Make(HeartbeatCobId(2), {}));                // heartbeat without state
    queue(CanFrame::Make(HeartbeatCobId(2), {0x42}));            // undefined NMT state
    queue(CanFrame::Make(EmcyCobId(3), {0x10, 0x23}));           // EMCY too short
    // well-formed but unasked for: an SDO answer with no request (ignored, not an anomaly)
    queue(CanFrame::Make(SdoTxCobId(4), {0x60, 0, 0, 0, 0, 0, 0, 0}), false);
    queue(CanFrame::Make(kCobNmt, {0x81}));  // NMT without node id
    CanFrame rtr = CanFrame::Make(TpdoCobId(0, 2), {});
    rtr.rtr = true;
    queue(rtr);                                         // remote frame
    queue(CanFrame::Make(0x1ABCDE, {1, 2, 3}), false);  // 29-bit: dropped by CanBus, uncounted
    std::mt19937 rng(7);
    for (int i = 0; i < 200; ++i) {  // garbage on nodes nobody configured (0x40..0x7E)
      const uint8_t node = static_cast<uint8_t>(0x40 + rng() % 0x3F);
      const uint32_t fn = (rng() % 14 + 1) * 0x80;
      CanFrame f;
      f.id = fn + node;
      f.len = static_cast<uint8_t>(rng() % 9);
      for (auto& b : f.data) b = static_cast<uint8_t>(rng());
      queue(f, f.id != kCobSync);
    }
    // a short session runs meanwhile: nothing of it may change
    exo::SessionConfig sc;
    sc.duration_s = 2;
    sc.realtime = true;
    exo::ReferenceWearer wearer;
    exo::PositionController controller;
    RecordingSink sink;
    exo::SessionRunner runner(sc, *rig.backend, wearer, controller, Gait(), {&sink}, nullptr);
    const exo::SessionOutcome outcome = runner.Run();
    for (const exo::SessionEvent& e : Drain(*rig.backend)) sink.PushEvent(e);
    QCOMPARE(outcome, exo::SessionOutcome::kCompleted);
    // the rogue bus sends 20 frames a cycle: on a loaded machine the 2 s session may end before
    // the last burst, so wait for every frame to be sent and counted (30 s: a hang limit only)
    QTRY_COMPARE_WITH_TIMEOUT(int(injector.Pending()), 0, 30000);
    QTRY_COMPARE_WITH_TIMEOUT(rig.backend->AuditStats().Anomalies(), expected, 30000);
    const FrameAuditStats a = rig.backend->AuditStats();
    qInfo("audit: %llu frames, %llu unknown id, %llu wrong length, %llu remote, %llu bad content",
          (unsigned long long)a.frames, (unsigned long long)a.unknown_id,
          (unsigned long long)a.wrong_length, (unsigned long long)a.remote,
          (unsigned long long)a.bad_content);
    QCOMPARE(a.Anomalies(), expected);
    QVERIFY(a.remote == 1 && a.bad_content == 1);
    QVERIFY(a.wrong_length >= 4);
    QVERIFY2(sink.Find(EventType::kInfo, "unexpected frames ignored"), qPrintable(sink.Dump()));
    const exo::BackendHealth h = rig.backend->Health();
    QVERIFY(!h.heartbeat_lost && !h.emcy && !h.bus_error);
    for (const auto& d : rig.nodes.drives) {
      QCOMPARE(d->Status().state, Cia402State::kOperationEnabled);
    }
    // the measured angles stayed those of the drives (no garbage decoded)
    exo::RobotState s;
    QCOMPARE(rig.backend->Read(&s), BackendStatus::kOk);
    const DriveNodeStatus rh = rig.drive(ExoJoint::kRightHip).Status();
    QVERIFY(std::abs(s.q[kExoJointIndex[0]] -
                     rig.config.drives[0].CountsToPosition(rh.position_counts)) < 0.05);
    for (const exo::Sample& x : sink.samples) {
      QVERIFY(!(x.flags & exo::kSampleSafetyHold));
    }
  }
};

QTEST_GUILESS_MAIN(CanBackendTest)
#include "can_backend_test.moc"
