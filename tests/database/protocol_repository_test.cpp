// Protocols: the JSON stored verbatim with its event rows and summary count, event validation
// at the boundaries (data-driven), and the rule that a protocol used by a started session is
// frozen.

#include "database/protocol_repository.h"

#include <QTemporaryDir>
#include <QtTest>
#include <string>

#include "database/database.h"
#include "database/session_repository.h"
#include "tests/database/test_support.h"

using namespace exo;
using exo::test::DbPath;
using exo::test::QueryInt;

namespace {

constexpr const char* kJson = R"({ "name": "Experiment 2", "events": [
  { "trigger": {"type": "time", "at_s": [2.0, 4.0]}, "segment": ["right_thigh", "right_shank"],
    "kind": "push", "magnitude_n": [30, 60], "direction": [0, 0, -1], "duration_s": 0.5 } ] })";

ProtocolRecord MakeProtocol() {
  ProtocolRecord p;
  p.name = "Experiment 2";
  p.description = "random pushes at thigh and shank";
  p.json = kJson;
  ProtocolEventRow time;
  time.trigger_kind = "time";
  time.trigger_value = 2.0;
  time.trigger_value_max = 4.0;
  time.segment = "right_thigh|right_shank";
  time.magnitude_n = 30;
  time.magnitude_max_n = 60;
  time.direction = {0, 0, -1};
  time.duration_s = 0.5;
  ProtocolEventRow phase;
  phase.kind = "interaction";
  phase.trigger_kind = "phase";
  phase.trigger_value = 0.3;
  phase.trigger_cycle = 2;
  phase.segment = "left_shank";
  phase.magnitude_n = 40;
  phase.direction = {1, 0, 0};
  phase.duration_s = -1;  // until released
  ProtocolEventRow angle;
  angle.trigger_kind = "joint_angle";
  angle.trigger_value = 0.15;
  angle.trigger_joint = "right_hip";
  angle.trigger_rising = false;
  angle.segment = "pelvis";
  angle.magnitude_n = 50;
  angle.direction = {0.6, 0.8, 0};
  angle.duration_s = 0.2;
  p.events = {time, phase, angle};
  return p;
}

}  // namespace

class ProtocolRepositoryTest : public QObject {
  Q_OBJECT

 private slots:
  void init() {
    dir_ = std::make_unique<QTemporaryDir>();
    db_ = std::make_unique<Database>(DbPath(*dir_));
  }
  void cleanup() {
    db_.reset();
    dir_.reset();
  }

  void storesJsonVerbatimWithEvents() {
    ProtocolRepository protocols(*db_);
    const ProtocolRecord p = MakeProtocol();
    const int64_t id = protocols.Add(p, "alice");
    const ProtocolRecord r = protocols.Get(id);
    QCOMPARE(r.name, p.name);
    QCOMPARE(r.description, p.description);
    QCOMPARE(r.json, std::string(kJson));
    QCOMPARE(r.events.size(), std::size_t{3});
    QVERIFY(r.events == p.events);
    QVERIFY(!r.events[1].trigger_value_max.has_value());
    QCOMPARE(protocols.EventCount(id), int64_t{3});
    QCOMPARE(QueryInt(*db_, "SELECT count(*) FROM perturbation_events"), int64_t{3});
    QCOMPARE(protocols.FindByName("experiment 2")->id, id);
    QCOMPARE(protocols.List().size(), std::size_t{1});
  }

  void updateReplacesEvents() {
    ProtocolRepository protocols(*db_);
    const int64_t id = protocols.Add(MakeProtocol(), "alice");
    ProtocolRecord p = protocols.Get(id);
    QVERIFY(!protocols.Update(p, "alice"));
    p.events.pop_back();
    p.events[0].magnitude_n = 35;
    QVERIFY(protocols.Update(p, "alice"));
    const ProtocolRecord r = protocols.Get(id);
    QVERIFY(r.events == p.events);
    QCOMPARE(protocols.EventCount(id), int64_t{2});
    QCOMPARE(QueryInt(*db_, "SELECT count(*) FROM perturbation_events"), int64_t{2});
  }

  void nameIsUnique() {
    ProtocolRepository protocols(*db_);
    protocols.Add(MakeProtocol(), "alice");
    ProtocolRecord again = MakeProtocol();
    again.name = "EXPERIMENT 2";
    try {
      protocols.Add(again, "alice");
      QFAIL("duplicate protocol name accepted");
    } catch (const ValidationError& e) {
      QCOMPARE(e.field(), std::string("name"));
    }
  }

  void startedSessionFreezesProtocol() {
    ProtocolRepository protocols(*db_);
    SessionRepository sessions(*db_);
    const int64_t id = protocols.Add(MakeProtocol(), "alice");
    SessionPlan plan;
    plan.protocol_id = id;
    plan.params = exo::test::MakeParams();
    const int64_t session = sessions.CreatePlanned(plan, "alice");

    ProtocolRecord p = protocols.Get(id);
    p.description = "edited while only planned";
    QVERIFY(protocols.Update(p, "alice"));  // a planned session does not freeze it
    QVERIFY_THROWS_EXCEPTION(DatabaseError, protocols.Remove(id, "alice"));

    SessionRunLock lock = sessions.MarkRunning(session, "alice");
    p.description = "edited after the session started";
    try {
      protocols.Update(p, "alice");
      QFAIL("a protocol of a started session was changed");
    } catch (const DatabaseError& e) {
      QVERIFY2(QString(e.what()).contains("cannot be changed"), e.what());
    }
    QCOMPARE(protocols.Get(id).description, std::string("edited while only planned"));
  }

  void eventValidation_data() {
    QTest::addColumn<int>("mutation");
    QTest::addColumn<bool>("valid");
    QTest::addColumn<QString>("field");
    QTest::newRow("baseline") << 0 << true << "";
    QTest::newRow("unknown trigger") << 1 << false << "events[0].trigger_kind";
    QTest::newRow("phase 1.0") << 2 << false << "events[0].trigger_value";
    QTest::newRow("phase 0.999") << 3 << true << "";
    QTest::newRow("time negative") << 4 << false << "events[0].trigger_value";
    QTest::newRow("time window reversed") << 5 << false << "events[0].trigger_value_max";
    QTest::newRow("unknown joint") << 6 << false << "events[0].trigger_joint";
    QTest::newRow("model joint name") << 7 << true << "";
    QTest::newRow("joint on a time trigger") << 8 << false << "events[0].trigger_joint";
    QTest::newRow("unknown segment") << 9 << false << "events[0].segment";
    QTest::newRow("empty alternative") << 10 << false << "events[0].segment";
    QTest::newRow("zero magnitude") << 11 << false << "events[0].magnitude_n";
    QTest::newRow("max magnitude") << 12 << true << "";
    QTest::newRow("above max magnitude") << 13 << false << "events[0].magnitude_n";
    QTest::newRow("magnitude range reversed") << 14 << false << "events[0].magnitude_max_n";
    QTest::newRow("non-unit direction") << 15 << false << "events[0].direction";
    QTest::newRow("zero duration") << 16 << false << "events[0].duration_s";
    QTest::newRow("until released") << 17 << true << "";
    QTest::newRow("unknown kind") << 18 << false << "events[0].kind";
    QTest::newRow("no json") << 19 << false << "json";
  }

  void eventValidation() {
    QFETCH(int, mutation);
    QFETCH(bool, valid);
    QFETCH(QString, field);
    ProtocolRecord p = MakeProtocol();
    ProtocolEventRow& e = p.events[0];  // the time-triggered one
    switch (mutation) {
      case 1:
        e.trigger_kind = "gait";
        break;
      case 2:
        e.trigger_kind = "phase";
        e.trigger_value = 1.0;
        e.trigger_value_max.reset();
        break;
      case 3:
        e.trigger_kind = "phase";
        e.trigger_value = 0.999;
        e.trigger_value_max.reset();
        break;
      case 4:
        e.trigger_value = -0.1;
        break;
      case 5:
        e.trigger_value_max = 1.0;
        break;
      case 6:
        e.trigger_kind = "joint_angle";
        e.trigger_value_max.reset();
        e.trigger_joint = "tail";
        break;
      case 7:
        e.trigger_kind = "joint_angle";
        e.trigger_value_max.reset();
        e.trigger_value = -0.2;
        e.trigger_joint = "left_knee_y";
        break;
      case 8:
        e.trigger_joint = "right_hip";
        break;
      case 9:
        e.segment = "left_arm";
        break;
      case 10:
        e.segment = "right_thigh|";
        break;
      case 11:
        e.magnitude_n = 0;
        break;
      case 12:
        e.magnitude_n = 1000;
        e.magnitude_max_n.reset();
        break;
      case 13:
        e.magnitude_n = 1000.5;
        e.magnitude_max_n.reset();
        break;
      case 14:
        e.magnitude_max_n = 20;
        break;
      case 15:
        e.direction = {0, 0, -0.9};
        break;
      case 16:
        e.duration_s = 0;
        break;
      case 17:
        e.duration_s = -1;
        break;
      case 18:
        e.kind = "kick";
        break;
      case 19:
        p.json = "  ";
        break;
      default:
        break;
    }
    ProtocolRepository protocols(*db_);
    if (valid) {
      QVERIFY(protocols.Add(p, "alice") > 0);
      return;
    }
    try {
      protocols.Add(p, "alice");
      QFAIL("invalid protocol accepted");
    } catch (const ValidationError& e) {
      QCOMPARE(QString::fromStdString(e.field()), field);
      QVERIFY2(QString(e.what()).contains(field), e.what());
    }
    QCOMPARE(QueryInt(*db_, "SELECT count(*) FROM protocols"), int64_t{0});
    QCOMPARE(QueryInt(*db_, "SELECT count(*) FROM perturbation_events"), int64_t{0});
  }

 private:
  std::unique_ptr<QTemporaryDir> dir_;
  std::unique_ptr<Database> db_;
};

QTEST_GUILESS_MAIN(ProtocolRepositoryTest)
#include "protocol_repository_test.moc"
