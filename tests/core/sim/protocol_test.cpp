// Perturbation protocols (core/sim/protocol.h): parsing, round trip, error messages, trigger
// timing in PerturbationScheduler and ExoSimulation, per-seed random draws.
#include <QDir>
#include <QtTest>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "core/control/observation.h"
#include "core/sim/exo_simulation.h"
#include "core/sim/protocol.h"
#include "tests/core/sim/sim_test_support.h"

using namespace exo;

namespace {

const std::string kProtocolDir = std::string(EXO_RESOURCE_DIR) + "/protocols";

// one event of every kind of trigger, ranges, lists and "until released"
constexpr char kFull[] = R"({
  "name": "all features", "description": "a test protocol", "source": "paper §6",
  "events": [
    {"trigger": {"type": "joint_angle", "joint": "right_hip", "flexion_rad": 0.15, "direction": "rising"},
     "segment": "right_thigh", "kind": "interaction", "magnitude_n": 60, "direction": [0, 0, -2]},
    {"trigger": {"type": "time", "at_s": [1.0, 3.0]}, "segment": ["right_thigh", "left_shank"],
     "kind": "push", "magnitude_n": [30, 60], "direction": [1, 1, 0], "duration_s": 0.25},
    {"trigger": {"type": "phase", "cycle": 2, "phase": 0.3}, "segment": "pelvis",
     "magnitude_n": 100, "direction": [-1, 0, 0], "duration_s": -1},
    {"trigger": {"type": "joint_angle", "joint": "left_knee", "flexion_rad": 0.4, "direction": "falling"},
     "segment": "left_shank", "kind": "push", "magnitude_n": 20, "duration_s": 1.5}
  ]})";

void CompareEvents(const PerturbationEvent& a, const PerturbationEvent& b) {
  QCOMPARE(a.trigger, b.trigger);
  QCOMPARE(a.at_lo_s, b.at_lo_s);
  QCOMPARE(a.at_hi_s, b.at_hi_s);
  QCOMPARE(a.cycle, b.cycle);
  QCOMPARE(a.phase, b.phase);
  QCOMPARE(a.joint, b.joint);
  QCOMPARE(a.flexion_rad, b.flexion_rad);
  QCOMPARE(a.rising, b.rising);
  QCOMPARE(a.segments, b.segments);
  QCOMPARE(a.kind, b.kind);
  QCOMPARE(a.magnitude_lo_n, b.magnitude_lo_n);
  QCOMPARE(a.magnitude_hi_n, b.magnitude_hi_n);
  QVERIFY((a.direction - b.direction).norm() < 1e-15);
  QCOMPARE(a.duration_s, b.duration_s);
}

void RoundTrip(const Protocol& p) {
  const std::string text = p.ToJson();
  const Protocol q = Protocol::FromJson(text, "<round trip>");
  QCOMPARE(q.name, p.name);
  QCOMPARE(q.description, p.description);
  QCOMPARE(q.source, p.source);
  QCOMPARE(q.events.size(), p.events.size());
  for (std::size_t i = 0; i < p.events.size(); ++i) {
    CompareEvents(q.events[i], p.events[i]);
    if (QTest::currentTestFailed()) return;
  }
}

std::array<double, kExoJointCount> Flexion(double right_hip, double left_knee = 0) {
  std::array<double, kExoJointCount> f{};
  f[static_cast<int>(ExoJoint::kRightHip)] = right_hip;
  f[static_cast<int>(ExoJoint::kLeftKnee)] = left_knee;
  return f;
}

Protocol One(const std::string& event_json) {
  return Protocol::FromJson(R"({"name": "one", "events": [)" + event_json + "]}");
}

}  // namespace

class ProtocolTest : public QObject {
  Q_OBJECT
 private slots:
  void shippedProtocolsParseAndRoundTrip() {
    std::vector<std::string> files;
    if (std::filesystem::is_directory(kProtocolDir)) {
      for (const auto& entry : std::filesystem::directory_iterator(kProtocolDir)) {
        if (entry.path().extension() == ".json") files.push_back(entry.path().string());
      }
    }
    if (files.empty()) QSKIP("resources/protocols/ holds no protocol yet");
    qInfo("%zu shipped protocols", files.size());
    for (const std::string& f : files) {
      Protocol p;
      try {
        p = Protocol::Load(f);
      } catch (const std::exception& e) {
        QFAIL(qPrintable(QString("%1: %2").arg(f.c_str(), e.what())));
      }
      QVERIFY2(!p.name.empty() && !p.events.empty(), f.c_str());
      RoundTrip(p);
      if (QTest::currentTestFailed()) QFAIL(f.c_str());
      // every shipped protocol can be armed
      PerturbationScheduler s(p);
      s.Reset(1);
      QCOMPARE(s.Events().size(), p.events.size());
    }
  }

  // paper §6: Experiments 1 and 2 load the right thigh centre with about 60 N downward when
  // the right hip has flexed about 0.15 / 0.45 rad; Test 2 has five random 30-60 N forces at
  // thigh and shank centres
  void shippedExperimentsFollowThePaper_data() {
    QTest::addColumn<QString>("file");
    QTest::addColumn<double>("flexion");
    QTest::newRow("Experiment 1") << "experiment1.json" << 0.15;
    QTest::newRow("Experiment 2") << "experiment2.json" << 0.45;
  }
  void shippedExperimentsFollowThePaper() {
    QFETCH(QString, file);
    QFETCH(double, flexion);
    const std::string path = kProtocolDir + "/" + file.toStdString();
    if (!std::filesystem::exists(path)) QSKIP("protocol not shipped yet");
    const Protocol p = Protocol::Load(path);
    QCOMPARE(p.events.size(), std::size_t{1});
    const PerturbationEvent& e = p.events[0];
    QCOMPARE(e.trigger, TriggerType::kJointAngle);
    QCOMPARE(e.joint, ExoJoint::kRightHip);
    QCOMPARE(e.flexion_rad, flexion);
    QVERIFY(e.rising);
    QCOMPARE(e.kind, PerturbationKind::kInteraction);
    QCOMPARE(e.segments, std::vector<Segment>{Segment::kRightThigh});
    QCOMPARE(e.magnitude_lo_n, 60.0);
    QVERIFY((e.direction - Eigen::Vector3d(0, 0, -1)).norm() < 1e-12);
  }

  void shippedTest2FollowsThePaper() {
    const std::string path = kProtocolDir + "/test2.json";
    if (!std::filesystem::exists(path)) QSKIP("protocol not shipped yet");
    const Protocol p = Protocol::Load(path);
    QCOMPARE(p.events.size(), std::size_t{5});
    for (const PerturbationEvent& e : p.events) {
      QCOMPARE(e.kind, PerturbationKind::kInteraction);
      QCOMPARE(e.magnitude_lo_n, 30.0);
      QCOMPARE(e.magnitude_hi_n, 60.0);
      QCOMPARE(e.segments.size(), std::size_t{4});
    }
  }

  // Experiment 1 in the walking simulation: it fires as the right hip flexes through 0.15 rad
  // and the downward force on the raised thigh pushes it back (F_x < 0 along the arc). The
  // session starts 0.08 cycles before the reference's own rising crossing, while the model is
  // still upright (under position control it topples within a second, and on a pelvis pitched
  // forward by 50 degrees "downward" no longer points backward along the arc).
  void experiment1FiresOnTheRisingHip() {
    const std::string path = kProtocolDir + "/experiment1.json";
    if (!std::filesystem::exists(path)) QSKIP("protocol not shipped yet");
    const auto gait = test::WalkingGait();
    const auto flexion = [&](double phase) {
      return ClinicalFlexion(ExoJoint::kRightHip, gait->At(phase).q[kExoJointIndex[0]]);
    };
    double crossing = -1;
    for (int i = 0; i < 1000 && crossing < 0; ++i) {
      if (flexion(i / 1000.0) < 0.15 && flexion((i + 1) / 1000.0) >= 0.15) crossing = i / 1000.0;
    }
    QVERIFY(crossing >= 0);
    ExoSimulation sim(SimConfig{}, gait);
    sim.SetProtocol(Protocol::Load(path), 1);
    sim.Reset(crossing - 0.08);
    JointTargets t;
    double previous = flexion(crossing - 0.08);
    int fires = 0;
    for (int k = 0; k < 60 && !sim.Fallen(); ++k) {
      // the scheduler sees the state each step starts from: it fires on the first step that
      // starts at or above 0.15 rad after one that started below
      const double now = sim.ExoFlexion()[static_cast<int>(ExoJoint::kRightHip)];
      ReferenceTargets(sim.Reference(), &t);
      sim.Step(t);
      if (sim.FiredCount()) {
        ++fires;
        QVERIFY2(k > 0 && previous < 0.15 && now >= 0.15, qPrintable(QString("%1 -> %2 rad").arg(previous).arg(now)));
        QVERIFY(sim.Interaction().Active());
        QCOMPARE(sim.Interaction().Leg(), ForceLeg::kRightThigh);
        // 60 N at the start, then the strap's spring (k = 4000 N/m) over the thigh centre's
        // travel in the step (r = 0.24 m at the hip's speed for 20 ms), twice for margin
        const double fx = sim.Interaction().LocalForce().x();
        const double travel_n = 4000 * 0.24 * std::abs(sim.JointVelocity(test::kRightHipY)) * 0.02;
        QVERIFY2(fx < -30 && fx > -(60 + 2 * travel_n),
                 qPrintable(QString("F_x %1 N, spring over the step %2 N").arg(fx).arg(travel_n)));
        QVERIFY2(sim.PelvisRotation()(2, 2) > 0.95, "the pelvis is no longer upright");
        QVERIFY(sim.Scheduler().Events()[0].fired);
      }
      previous = now;
    }
    QCOMPARE(fires, 1);
  }

  void parsesEveryField() {
    const Protocol p = Protocol::FromJson(kFull);
    QCOMPARE(p.name, std::string("all features"));
    QCOMPARE(p.source, std::string("paper §6"));
    QCOMPARE(p.events.size(), std::size_t{4});
    const PerturbationEvent& e0 = p.events[0];
    QCOMPARE(e0.trigger, TriggerType::kJointAngle);
    QCOMPARE(e0.joint, ExoJoint::kRightHip);
    QCOMPARE(e0.flexion_rad, 0.15);
    QVERIFY(e0.rising);
    QCOMPARE(e0.kind, PerturbationKind::kInteraction);
    QCOMPARE(e0.segments, std::vector<Segment>{Segment::kRightThigh});
    QVERIFY((e0.direction - Eigen::Vector3d(0, 0, -1)).norm() < 1e-15);  // normalised
    const PerturbationEvent& e1 = p.events[1];
    QCOMPARE(e1.at_lo_s, 1.0);
    QCOMPARE(e1.at_hi_s, 3.0);
    QCOMPARE(e1.magnitude_lo_n, 30.0);
    QCOMPARE(e1.magnitude_hi_n, 60.0);
    QCOMPARE(e1.segments, (std::vector<Segment>{Segment::kRightThigh, Segment::kLeftShank}));
    QVERIFY(std::abs(e1.direction.x() - std::sqrt(0.5)) < 1e-15);
    QCOMPARE(e1.duration_s, 0.25);
    const PerturbationEvent& e2 = p.events[2];
    QCOMPARE(e2.trigger, TriggerType::kPhase);
    QCOMPARE(e2.cycle, 2);
    QCOMPARE(e2.phase, 0.3);
    QCOMPARE(e2.kind, PerturbationKind::kPush);  // the default
    QCOMPARE(e2.duration_s, -1.0);
    const PerturbationEvent& e3 = p.events[3];
    QCOMPARE(e3.joint, ExoJoint::kLeftKnee);
    QVERIFY(!e3.rising);
    QVERIFY((e3.direction - Eigen::Vector3d(0, 0, -1)).norm() < 1e-15);  // the default
  }

  void roundTrips() { RoundTrip(Protocol::FromJson(kFull)); }

  void errorsNameFieldAndEvent_data() {
    QTest::addColumn<QString>("json");
    QTest::addColumn<QStringList>("mentions");
    const QString ok = R"({"trigger": {"type": "time", "at_s": 1}, "segment": "right_thigh", "magnitude_n": 50})";
    const auto wrap = [&](const QString& second) {
      return QString(R"({"name": "p", "events": [%1, %2]})").arg(ok, second);
    };
    QTest::newRow("missing trigger") << wrap(R"({"segment": "right_thigh", "magnitude_n": 50})")
                                     << QStringList{"event 1", "'trigger'"};
    QTest::newRow("bad trigger type") << wrap(R"({"trigger": {"type": "sometimes"}, "segment": "right_thigh", "magnitude_n": 50})")
                                      << QStringList{"event 1", "'trigger.type'", "sometimes"};
    QTest::newRow("trigger type not a string") << wrap(R"({"trigger": {"type": 3}, "segment": "right_thigh", "magnitude_n": 50})")
                                               << QStringList{"event 1", "'trigger.type'"};
    QTest::newRow("missing at_s") << wrap(R"({"trigger": {"type": "time"}, "segment": "right_thigh", "magnitude_n": 50})")
                                  << QStringList{"event 1", "at_s", "missing"};
    QTest::newRow("phase out of range") << wrap(R"({"trigger": {"type": "phase", "cycle": 1, "phase": 1.2}, "segment": "right_thigh", "magnitude_n": 50})")
                                        << QStringList{"event 1", "'trigger.phase'"};
    QTest::newRow("bad joint") << wrap(R"({"trigger": {"type": "joint_angle", "joint": "right_ankle", "flexion_rad": 0.1}, "segment": "right_thigh", "magnitude_n": 50})")
                               << QStringList{"event 1", "'trigger.joint'", "right_ankle"};
    QTest::newRow("crossing direction not a string") << wrap(R"({"trigger": {"type": "joint_angle", "joint": "right_hip", "flexion_rad": 0.1, "direction": 1}, "segment": "right_thigh", "magnitude_n": 50})")
                                                     << QStringList{"event 1", "'trigger.direction'"};
    QTest::newRow("bad segment") << wrap(R"({"trigger": {"type": "time", "at_s": 1}, "segment": "right_arm", "magnitude_n": 50})")
                                 << QStringList{"event 1", "'segment'", "right_arm"};
    QTest::newRow("bad segment in a list") << wrap(R"({"trigger": {"type": "time", "at_s": 1}, "segment": ["left_thigh", "tail"], "magnitude_n": 50})")
                                           << QStringList{"event 1", "'segment'", "tail"};
    QTest::newRow("magnitude out of range") << wrap(R"({"trigger": {"type": "time", "at_s": 1}, "segment": "right_thigh", "magnitude_n": 1500})")
                                            << QStringList{"event 1", "'magnitude_n'", "1500"};
    QTest::newRow("negative magnitude") << wrap(R"({"trigger": {"type": "time", "at_s": 1}, "segment": "right_thigh", "magnitude_n": -5})")
                                        << QStringList{"event 1", "'magnitude_n'"};
    QTest::newRow("magnitude range reversed") << wrap(R"({"trigger": {"type": "time", "at_s": 1}, "segment": "right_thigh", "magnitude_n": [60, 30]})")
                                              << QStringList{"event 1", "'magnitude_n'"};
    QTest::newRow("magnitude not a number") << wrap(R"({"trigger": {"type": "time", "at_s": 1}, "segment": "right_thigh", "magnitude_n": "strong"})")
                                            << QStringList{"event 1", "'magnitude_n'"};
    QTest::newRow("interaction on the pelvis") << wrap(R"({"trigger": {"type": "time", "at_s": 1}, "segment": "pelvis", "kind": "interaction", "magnitude_n": 50})")
                                               << QStringList{"event 1", "'segment'", "pelvis"};
    QTest::newRow("unknown kind") << wrap(R"({"trigger": {"type": "time", "at_s": 1}, "segment": "right_thigh", "kind": "shove", "magnitude_n": 50})")
                                  << QStringList{"event 1", "'kind'", "shove"};
    QTest::newRow("kind not a string") << wrap(R"({"trigger": {"type": "time", "at_s": 1}, "segment": "right_thigh", "kind": 2, "magnitude_n": 50})")
                                       << QStringList{"event 1", "'kind'"};
    QTest::newRow("zero direction") << wrap(R"({"trigger": {"type": "time", "at_s": 1}, "segment": "right_thigh", "magnitude_n": 50, "direction": [0, 0, 0]})")
                                    << QStringList{"event 1", "'direction'"};
    QTest::newRow("zero duration") << wrap(R"({"trigger": {"type": "time", "at_s": 1}, "segment": "right_thigh", "magnitude_n": 50, "duration_s": 0})")
                                   << QStringList{"event 1", "'duration_s'"};
    QTest::newRow("bad JSON") << QString(R"({"name": "p", "events": [)") << QStringList{"<text>", "not valid JSON"};
    QTest::newRow("name missing") << QString(R"({"events": []})") << QStringList{"'name'"};
    QTest::newRow("name not a string") << QString(R"({"name": 7, "events": []})") << QStringList{"'name'"};
    QTest::newRow("description not a string") << QString(R"({"name": "p", "description": [], "events": []})")
                                              << QStringList{"'description'"};
    QTest::newRow("events not a list") << QString(R"({"name": "p", "events": {}})") << QStringList{"'events'"};
  }
  void errorsNameFieldAndEvent() {
    QFETCH(QString, json);
    QFETCH(QStringList, mentions);
    try {
      Protocol::FromJson(json.toStdString());
      QFAIL("accepted");
    } catch (const std::invalid_argument& e) {
      const QString message = e.what();
      for (const QString& m : mentions) {
        QVERIFY2(message.contains(m), qPrintable(QString("'%1' does not mention %2").arg(message, m)));
      }
    } catch (const std::exception& e) {
      QFAIL(qPrintable(QString("not std::invalid_argument: %1").arg(e.what())));
    }
  }

  void loadNamesTheFile() {
    const std::string missing = "/nonexistent/protocol.json";
    try {
      Protocol::Load(missing);
      QFAIL("loaded a missing file");
    } catch (const std::runtime_error& e) {
      QVERIFY(QString(e.what()).contains(missing.c_str()));
    }
    const QString dir = qEnvironmentVariable("EXO_TEST_TMP", QDir::tempPath());
    QDir().mkpath(dir);
    const std::string path = (dir + "/protocol_test_bad.json").toStdString();
    {
      std::ofstream out(path);
      out << R"({"name": "p", "events": [{"trigger": {"type": "time", "at_s": 1}, "segment": "knee", "magnitude_n": 5}]})";
    }
    try {
      Protocol::Load(path);
      QFAIL("loaded an invalid file");
    } catch (const std::invalid_argument& e) {
      QVERIFY(QString(e.what()).contains(path.c_str()));
      QVERIFY(QString(e.what()).contains("'segment'"));
    }
    std::filesystem::remove(path);
  }

  void timeTriggerFiresOnceAtItsInstant_data() {
    QTest::addColumn<double>("at");
    QTest::newRow("0.2 s") << 0.2;
    QTest::newRow("1.0 s") << 1.0;
    QTest::newRow("1.01 s (between ticks)") << 1.01;
    QTest::newRow("2.34 s") << 2.34;
    QTest::newRow("0 s") << 0.0;
  }
  void timeTriggerFiresOnceAtItsInstant() {
    QFETCH(double, at);
    PerturbationScheduler s(One(QString(R"({"trigger": {"type": "time", "at_s": %1}, "segment": "pelvis", "magnitude_n": 50})")
                                    .arg(at, 0, 'g', 17).toStdString()));
    std::array<std::size_t, PerturbationScheduler::kMaxEvents> fired{};
    const int expected_tick = static_cast<int>(std::ceil(at / 0.02 - 1e-9));
    int fires = 0;
    for (int k = 0; k < 200; ++k) {
      const double t = k * 0.02;
      const std::size_t n = s.Update(t, t / 1.2, Flexion(0), fired);
      if (n) {
        QCOMPARE(n, std::size_t{1});
        QCOMPARE(fired[0], std::size_t{0});
        QVERIFY2(k == expected_tick, qPrintable(QString("fired at tick %1, expected %2").arg(k).arg(expected_tick)));
        QCOMPARE(s.Events()[0].fired_at_s, t);
        ++fires;
      }
    }
    QCOMPARE(fires, 1);
    QVERIFY(s.Events()[0].fired);
  }

  // the same through ExoSimulation's clock: the event starts in the step that begins at at_s
  void timeTriggerInTheSimulation_data() {
    QTest::addColumn<double>("at");
    for (double at : {0.2, 0.5, 1.0, 1.4}) QTest::newRow(qPrintable(QString::number(at))) << at;
  }
  void timeTriggerInTheSimulation() {
    QFETCH(double, at);
    ExoSimulation sim(SimConfig{}, test::StandingGait());
    sim.SetProtocol(One(QString(R"({"trigger": {"type": "time", "at_s": %1}, "segment": "pelvis", "magnitude_n": 20, "duration_s": 0.1})")
                            .arg(at).toStdString()),
                    3);
    sim.Reset(0);
    int fires = 0;
    for (int k = 0; k < 100; ++k) {
      const double start = sim.Time();
      sim.Step(test::ZeroTargets());
      if (sim.FiredCount()) {
        QVERIFY2(std::abs(start - at) < 1e-9, qPrintable(QString("fired in the step starting at %1 s").arg(start, 0, 'g', 17)));
        QVERIFY(sim.PushActive());
        ++fires;
      }
    }
    QCOMPARE(fires, 1);
    // the clock does not drift: 100 steps of 20 ms are 2 s
    QCOMPARE(sim.Time(), 2.0);
  }

  void phaseTriggerFiresOnceAtItsCycle() {
    PerturbationScheduler s(One(R"({"trigger": {"type": "phase", "cycle": 1, "phase": 0.3}, "segment": "pelvis", "magnitude_n": 50})"));
    std::array<std::size_t, PerturbationScheduler::kMaxEvents> fired{};
    int fires = 0;
    double fired_cycles = -1;
    for (int k = 0; k < 300; ++k) {
      const double cycles = 0.1 + k * 0.01;  // started at phase 0.1
      if (s.Update(k * 0.02, cycles, Flexion(0), fired)) {
        ++fires;
        fired_cycles = cycles;
      }
    }
    QCOMPARE(fires, 1);
    QVERIFY2(fired_cycles >= 1.3 && fired_cycles < 1.3 + 0.01 + 1e-12, qPrintable(QString::number(fired_cycles)));
  }

  void jointAngleTriggerFiresOnTheCrossing_data() {
    QTest::addColumn<bool>("rising");
    QTest::newRow("rising") << true;
    QTest::newRow("falling") << false;
  }
  void jointAngleTriggerFiresOnTheCrossing() {
    QFETCH(bool, rising);
    const char* dir = rising ? "rising" : "falling";
    PerturbationScheduler s(One(QString(R"({"trigger": {"type": "joint_angle", "joint": "right_hip", "flexion_rad": 0.15, "direction": "%1"}, "segment": "right_thigh", "magnitude_n": 60, "kind": "interaction"})")
                                    .arg(dir).toStdString()));
    std::array<std::size_t, PerturbationScheduler::kMaxEvents> fired{};
    // starts above the threshold (no crossing yet), then oscillates 0.3 sin(2 pi t / 1.2) + 0.1
    int fires = 0;
    double before = 0, after = 0;
    double previous = 0.2;
    QCOMPARE(s.Update(0, 0, Flexion(previous), fired), std::size_t{0});
    for (int k = 1; k < 200; ++k) {
      const double t = k * 0.02;
      const double q = 0.1 + 0.3 * std::sin(2 * M_PI * t / 1.2 + 0.3);
      if (s.Update(t, t / 1.2, Flexion(q), fired)) {
        ++fires;
        before = previous;
        after = q;
      }
      previous = q;
    }
    QCOMPARE(fires, 1);  // three cycles, three crossings each way: only the first fires
    if (rising) {
      QVERIFY2(before < 0.15 && after >= 0.15, qPrintable(QString("%1 -> %2").arg(before).arg(after)));
    } else {
      QVERIFY2(before > 0.15 && after <= 0.15, qPrintable(QString("%1 -> %2").arg(before).arg(after)));
    }
    // Reset re-arms it
    s.Reset(0);
    QCOMPARE(s.Update(0, 0, Flexion(rising ? 0.1 : 0.2), fired), std::size_t{0});
    QCOMPARE(s.Update(0.02, 0, Flexion(rising ? 0.2 : 0.1), fired), std::size_t{1});
  }

  void firstSampleAboveTheThresholdIsNoCrossing() {
    PerturbationScheduler s(One(R"({"trigger": {"type": "joint_angle", "joint": "left_knee", "flexion_rad": 0.4}, "segment": "left_shank", "magnitude_n": 10})"));
    std::array<std::size_t, PerturbationScheduler::kMaxEvents> fired{};
    QCOMPARE(s.Update(0, 0, Flexion(0, 0.9), fired), std::size_t{0});
    QCOMPARE(s.Update(0.02, 0, Flexion(0, 1.0), fired), std::size_t{0});
    QCOMPARE(s.Update(0.04, 0, Flexion(0, 0.3), fired), std::size_t{0});  // falling: not this trigger
    QCOMPARE(s.Update(0.06, 0, Flexion(0, 0.4), fired), std::size_t{1});  // reaches it: fires
  }

  void simultaneousEventsFireTogether() {
    const Protocol p = Protocol::FromJson(R"({"name": "p", "events": [
      {"trigger": {"type": "time", "at_s": 0.5}, "segment": "pelvis", "magnitude_n": 5},
      {"trigger": {"type": "time", "at_s": 0.1}, "segment": "pelvis", "magnitude_n": 5},
      {"trigger": {"type": "time", "at_s": 0.5}, "segment": "left_thigh", "magnitude_n": 5}]})");
    PerturbationScheduler s(p);
    std::array<std::size_t, PerturbationScheduler::kMaxEvents> fired{};
    QCOMPARE(s.Update(0.1, 0, Flexion(0), fired), std::size_t{1});
    QCOMPARE(fired[0], std::size_t{1});
    QCOMPARE(s.Update(0.3, 0, Flexion(0), fired), std::size_t{0});
    QCOMPARE(s.Update(0.5, 0, Flexion(0), fired), std::size_t{2});
    QCOMPARE(fired[0], std::size_t{0});
    QCOMPARE(fired[1], std::size_t{2});
  }

  void randomRangesAreReproduciblePerSeed() {
    const Protocol p = Protocol::FromJson(R"({"name": "Test 2", "events": [
      {"trigger": {"type": "time", "at_s": [1, 3]}, "segment": ["right_thigh", "left_thigh", "right_shank", "left_shank"],
       "kind": "interaction", "magnitude_n": [30, 60]},
      {"trigger": {"type": "time", "at_s": 4}, "segment": "pelvis", "magnitude_n": 80}]})");
    std::set<double> magnitudes, times;
    std::set<Segment> segments;
    for (uint64_t seed = 1; seed <= 20; ++seed) {
      PerturbationScheduler a(p), b(p);
      a.Reset(seed);
      b.Reset(seed);
      const ResolvedPerturbation& r = a.Events()[0];
      QCOMPARE(r.magnitude_n, b.Events()[0].magnitude_n);
      QCOMPARE(r.at_s, b.Events()[0].at_s);
      QCOMPARE(r.segment, b.Events()[0].segment);
      QVERIFY(r.magnitude_n >= 30 && r.magnitude_n <= 60);
      QVERIFY(r.at_s >= 1 && r.at_s <= 3);
      // fixed values are not drawn
      QCOMPARE(a.Events()[1].magnitude_n, 80.0);
      QCOMPARE(a.Events()[1].at_s, 4.0);
      QCOMPARE(a.Events()[1].segment, Segment::kPelvis);
      // Reset with the same seed again: the same draws
      a.Reset(seed);
      QCOMPARE(a.Events()[0].magnitude_n, b.Events()[0].magnitude_n);
      magnitudes.insert(r.magnitude_n);
      times.insert(r.at_s);
      segments.insert(r.segment);
    }
    QCOMPARE(magnitudes.size(), std::size_t{20});
    QCOMPARE(times.size(), std::size_t{20});
    QCOMPARE(segments.size(), std::size_t{4});
    // the simulation re-arms the same draws on every Reset
    ExoSimulation sim(SimConfig{}, test::StandingGait());
    sim.SetProtocol(p, 11);
    const double m = sim.Scheduler().Events()[0].magnitude_n;
    sim.Reset(0.5);
    QCOMPARE(sim.Scheduler().Events()[0].magnitude_n, m);
    sim.SetProtocol(p, 12);
    QVERIFY(sim.Scheduler().Events()[0].magnitude_n != m);
  }

  void tooManyEventsAreRefused() {
    Protocol p;
    p.name = "many";
    p.events.resize(PerturbationScheduler::kMaxEvents + 1);
    for (auto& e : p.events) e.segments = {Segment::kPelvis};
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, PerturbationScheduler{p});
    try {
      Protocol::FromJson(p.ToJson());
      QFAIL("accepted 65 events");
    } catch (const std::invalid_argument& e) {
      QVERIFY(QString(e.what()).contains("64"));
    }
  }
};

QTEST_APPLESS_MAIN(ProtocolTest)
#include "protocol_test.moc"
