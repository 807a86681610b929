// Sessions: planning with a parameter snapshot, the status lifecycle, listing, metrics, the
// sample/event round trip (NaN included), and the recovery of sessions whose recorder died.

#include "database/session_repository.h"

#include <QTemporaryDir>
#include <QtTest>
#include <cmath>
#include <limits>
#include <string>

#include "database/audit_log.h"
#include "database/database.h"
#include "database/metric_repository.h"
#include "database/patient_repository.h"
#include "database/sample_repository.h"
#include "tests/database/test_support.h"

using namespace exo;
using exo::test::DbPath;
using exo::test::MakeParams;
using exo::test::MakePatient;
using exo::test::MakeSample;
using exo::test::QueryInt;

class SessionRepositoryTest : public QObject {
  Q_OBJECT

 private slots:
  void init() {
    dir_ = std::make_unique<QTemporaryDir>();
    path_ = DbPath(*dir_);
    db_ = std::make_unique<Database>(path_);
    patient_ = PatientRepository(*db_).Add(MakePatient(), "alice");
  }
  void cleanup() {
    db_.reset();
    dir_.reset();
  }

  void plannedSessionKeepsItsParameters() {
    SessionRepository sessions(*db_);
    SessionPlan plan;
    plan.patient_id = patient_;
    plan.params = MakeParams();
    plan.params.mode = SessionMode::kHardware;
    plan.notes = "trial 1 of 3";
    const int64_t id = sessions.CreatePlanned(plan, "alice");
    const SessionRecord r = sessions.Get(id);
    QCOMPARE(r.status, SessionStatus::kPlanned);
    QCOMPARE(r.patient_id, std::optional<int64_t>(patient_));
    QVERIFY(!r.protocol_id.has_value());
    QCOMPARE(r.notes, plan.notes);
    QVERIFY(!r.planned_at.empty());
    QVERIFY(r.started_at.empty() && r.ended_at.empty() && r.run_by.empty());
    const SessionParams& p = r.params;
    QCOMPARE(p.controller, plan.params.controller);
    QCOMPARE(p.mode, SessionMode::kHardware);
    QVERIFY(!p.duration_s.has_value());
    QCOMPARE(p.gait_cycles, std::optional<int>(10));
    QCOMPARE(p.walking_speed_mps, 0.6);
    QCOMPARE(p.body_weight_support_pct, 20.0);
    QCOMPARE(p.friction, 0.9);
    QCOMPARE(p.f_max_hip_n, 300.0);
    QCOMPARE(p.f_max_knee_n, 65.0);
    QCOMPARE(p.f_min_n, 10.0);
    QCOMPARE(p.safety_threshold_n, 180.0);
    QCOMPARE(p.seed, uint64_t{0xFEEDFACECAFEBEEFull});
  }

  void parameterValidation_data() {
    QTest::addColumn<int>("mutation");
    QTest::addColumn<QString>("field");
    QTest::newRow("no controller") << 1 << "controller";
    QTest::newRow("duration and cycles") << 2 << "duration_s";
    QTest::newRow("neither length") << 3 << "duration_s";
    QTest::newRow("zero duration") << 4 << "duration_s";
    QTest::newRow("zero cycles") << 5 << "gait_cycles";
    QTest::newRow("too fast") << 6 << "walking_speed_mps";
    QTest::newRow("support above 100 %") << 7 << "body_weight_support_pct";
    QTest::newRow("no friction") << 8 << "friction";
    QTest::newRow("f_min above knee f_max") << 9 << "f_min_n";
    QTest::newRow("negative threshold") << 10 << "safety_threshold_n";
    QTest::newRow("unknown patient") << 11 << "patient_id";
    QTest::newRow("unknown protocol") << 12 << "protocol_id";
  }

  void parameterValidation() {
    QFETCH(int, mutation);
    QFETCH(QString, field);
    SessionPlan plan;
    plan.patient_id = patient_;
    plan.params = MakeParams();
    SessionParams& p = plan.params;
    switch (mutation) {
      case 1:
        p.controller = " ";
        break;
      case 2:
        p.duration_s = 60;
        break;
      case 3:
        p.gait_cycles.reset();
        break;
      case 4:
        p.gait_cycles.reset();
        p.duration_s = 0;
        break;
      case 5:
        p.gait_cycles = 0;
        break;
      case 6:
        p.walking_speed_mps = 2.01;
        break;
      case 7:
        p.body_weight_support_pct = 100.5;
        break;
      case 8:
        p.friction = 0;
        break;
      case 9:
        p.f_min_n = 70;
        break;
      case 10:
        p.safety_threshold_n = -1;
        break;
      case 11:
        plan.patient_id = 999;
        break;
      case 12:
        plan.protocol_id = 999;
        break;
      default:
        break;
    }
    try {
      SessionRepository(*db_).CreatePlanned(plan, "alice");
      QFAIL("invalid session plan accepted");
    } catch (const ValidationError& e) {
      QCOMPARE(QString::fromStdString(e.field()), field);
      QVERIFY2(QString(e.what()).contains(field), e.what());
    }
    QCOMPARE(QueryInt(*db_, "SELECT count(*) FROM sessions"), int64_t{0});
    QCOMPARE(QueryInt(*db_, "SELECT count(*) FROM session_params"), int64_t{0});
  }

  void lifecycle() {
    SessionRepository sessions(*db_);
    SessionPlan plan;
    plan.patient_id = patient_;
    plan.params = MakeParams();
    const int64_t id = sessions.CreatePlanned(plan, "alice");
    QVERIFY_THROWS_EXCEPTION(DatabaseError, sessions.MarkCompleted(id, "alice"));
    QVERIFY_THROWS_EXCEPTION(DatabaseError, sessions.MarkInterrupted(id, "alice"));
    {
      SessionRunLock lock = sessions.MarkRunning(id, "bob");
      QVERIFY(lock.held());
      QVERIFY(SessionRunLock::IsHeld(db_->file_name(), id));
      QVERIFY_THROWS_EXCEPTION(DatabaseError, sessions.MarkRunning(id, "bob"));
      const SessionRecord running = sessions.Get(id);
      QCOMPARE(running.status, SessionStatus::kRunning);
      QCOMPARE(running.run_by, std::string("bob"));
      QVERIFY(!running.started_at.empty());
      sessions.MarkCompleted(id, "bob");
    }
    QVERIFY(!SessionRunLock::IsHeld(db_->file_name(), id));
    const SessionRecord done = sessions.Get(id);
    QCOMPARE(done.status, SessionStatus::kCompleted);
    QVERIFY(!done.ended_at.empty());
    QVERIFY(done.started_at <= done.ended_at);
    QVERIFY_THROWS_EXCEPTION(DatabaseError, sessions.MarkAborted(id, "bob"));
    QVERIFY_THROWS_EXCEPTION(DatabaseError, sessions.MarkRunning(id, "bob"));
    QCOMPARE(sessions.Get(id).status, SessionStatus::kCompleted);

    const int64_t cancelled = sessions.CreatePlanned(plan, "alice");
    sessions.MarkAborted(cancelled, "alice", "patient did not come");
    QCOMPARE(sessions.Get(cancelled).status, SessionStatus::kAborted);

    sessions.UpdateNotes(id, "good trial", "bob");
    QCOMPARE(sessions.Get(id).notes, std::string("good trial"));
  }

  void listsByPatientAndAll() {
    SessionRepository sessions(*db_);
    const int64_t other = PatientRepository(*db_).Add(MakePatient("P002"), "alice");
    SessionPlan plan;
    plan.params = MakeParams();
    plan.patient_id = patient_;
    const int64_t a = sessions.CreatePlanned(plan, "alice");
    plan.patient_id = other;
    const int64_t b = sessions.CreatePlanned(plan, "alice");
    plan.patient_id = patient_;
    plan.params.controller = "admittance";
    const int64_t c = sessions.CreatePlanned(plan, "alice");
    plan.patient_id.reset();  // a simulation without a patient
    const int64_t d = sessions.CreatePlanned(plan, "alice");

    const auto mine = sessions.ListByPatient(patient_);
    QCOMPARE(mine.size(), std::size_t{2});
    QCOMPARE(mine[0].id, a);
    QCOMPARE(mine[1].id, c);
    QCOMPARE(mine[1].params.controller, std::string("admittance"));
    QCOMPARE(sessions.ListByPatient(other).size(), std::size_t{1});
    QCOMPARE(sessions.ListByPatient(other)[0].id, b);
    const auto all = sessions.ListAll();
    QCOMPARE(all.size(), std::size_t{4});
    QCOMPARE(all[3].id, d);
    QVERIFY(!all[3].patient_id.has_value());
  }

  void metricsRoundTrip() {
    SessionPlan plan;
    plan.params = MakeParams();
    const int64_t id = SessionRepository(*db_).CreatePlanned(plan, "alice");
    MetricRepository metrics(*db_);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    metrics.Store(id, {{"dtw_left_hip", 3.26895, "rad"},
                       {"support_pct_100", 87.5, "%"},
                       {"force_response_settle_mean", nan, "s"}});
    metrics.Store(id, {{"support_pct_100", 90.0, "%"}, {"falls", 0, "count"}});
    const std::vector<MetricValue> r = metrics.Read(id);
    QCOMPARE(r.size(), std::size_t{4});
    QCOMPARE(r[0].name, std::string("dtw_left_hip"));
    QCOMPARE(r[0].value, 3.26895);
    QCOMPARE(r[0].unit, std::string("rad"));
    QCOMPARE(r[1].value, 90.0);  // replaced in place
    QVERIFY(std::isnan(r[2].value));
    QCOMPARE(r[3].name, std::string("falls"));
    QVERIFY_THROWS_EXCEPTION(ValidationError, metrics.Store(id, {{"a", 1, ""}, {"a", 2, ""}}));
    QVERIFY_THROWS_EXCEPTION(DatabaseError, metrics.Store(999, {{"a", 1, ""}}));
    QCOMPARE(metrics.Read(id).size(), std::size_t{4});
  }

  void samplesAndEventsRoundTrip() {
    SessionPlan plan;
    plan.params = MakeParams();
    const int64_t id = SessionRepository(*db_).CreatePlanned(plan, "alice");
    SampleRepository samples(*db_);
    std::vector<Sample> written;
    {
      Transaction tx(*db_);
      for (int i = 0; i < 50; ++i) {
        Sample s = MakeSample(i);
        if (i == 7) {
          s.zmp[0] = std::numeric_limits<double>::quiet_NaN();  // e.g. airborne: undefined
          s.force_leg = ForceLeg::kNone;
        }
        samples.AppendSample(id, i * 2, s);  // every other tick: gaps are kept
        written.push_back(s);
      }
      samples.AppendEvent(id, SessionEvent::Make(0.1, EventType::kPerturbationStart,
                                                 "push right_thigh 45 N", 3, 45.0));
      samples.AppendEvent(id, SessionEvent::Make(0.3, EventType::kEmergencyStop, "e-stop"));
      tx.Commit();
    }
    const std::vector<Sample> read = samples.ReadSamples(id);
    QCOMPARE(read.size(), written.size());
    for (std::size_t i = 0; i < read.size(); ++i) {
      const std::string diff = exo::test::SampleDifference(read[i], written[i]);
      QVERIFY2(diff.empty(), (std::to_string(i) + ": " + diff).c_str());
    }
    QVERIFY(std::isnan(read[7].zmp[0]));
    QCOMPARE(samples.CountSamples(id), int64_t{50});
    QCOMPARE(samples.ReadTicks(id).back(), int64_t{98});
    const std::vector<Sample> window = samples.ReadSamplesBetween(id, 0.1, 0.2);
    QCOMPARE(window.size(), std::size_t{11});
    QCOMPARE(window.front().time_s, 0.1);
    // the derived flag columns are queryable
    QCOMPARE(QueryInt(*db_, "SELECT count(*) FROM samples WHERE inside = 1"),
             int64_t{25});  // flags = i % 64, bit 0 set for odd i
    QCOMPARE(QueryInt(*db_, "SELECT count(*) FROM samples WHERE abnormal = 1 AND corrected = 1"),
             int64_t{12});

    const std::vector<SessionEvent> events = samples.ReadEvents(id);
    QCOMPARE(events.size(), std::size_t{2});
    QCOMPARE(events[0].type, EventType::kPerturbationStart);
    QCOMPARE(events[0].Message(), std::string_view("push right_thigh 45 N"));
    QCOMPARE(events[0].code, 3);
    QCOMPARE(events[0].value, 45.0);
    QCOMPARE(events[1].type, EventType::kEmergencyStop);
    QCOMPARE(events[1].time_s, 0.3);
    QVERIFY_THROWS_EXCEPTION(DatabaseError, samples.AppendSample(id, 0, MakeSample(0)));
    QVERIFY_THROWS_EXCEPTION(DatabaseError, samples.AppendSample(999, 0, MakeSample(0)));
  }

  void orphanedRunningSessionIsInterruptedAtOpen() {
    SessionRepository sessions(*db_);
    SessionPlan plan;
    plan.params = MakeParams();
    const int64_t live = sessions.CreatePlanned(plan, "alice");
    const int64_t dead = sessions.CreatePlanned(plan, "alice");
    SessionRunLock live_lock = sessions.MarkRunning(live, "bob");
    {
      SessionRunLock dead_lock = sessions.MarkRunning(dead, "bob");
      Transaction tx(*db_);
      SampleRepository samples(*db_);
      samples.AppendSample(dead, 0, MakeSample(0));
      samples.AppendSample(dead, 1, MakeSample(1));
      tx.Commit();
    }  // the recorder of `dead` is gone, its status still says running

    Database reopened(path_, DatabaseOptions{std::chrono::milliseconds(1000), "recovery"});
    QCOMPARE(reopened.interrupted_at_open(), std::vector<int64_t>{dead});
    SessionRepository again(reopened);
    QCOMPARE(again.Get(dead).status, SessionStatus::kInterrupted);
    QCOMPARE(again.Get(live).status, SessionStatus::kRunning);  // its lock is held
    const std::vector<AuditEntry> audit = AuditLog(reopened).List("sessions", dead);
    QCOMPARE(audit.back().who, std::string("recovery"));
    QVERIFY2(QString::fromStdString(audit.back().change)
                 .contains("running -> interrupted: recorder gone, found at open; 2 samples kept, "
                           "last at t = 0.010 s"),
             audit.back().change.c_str());

    // a second open finds nothing more to do
    Database third(path_);
    QVERIFY(third.interrupted_at_open().empty());
    live_lock.Release();
    Database fourth(path_);
    QCOMPARE(fourth.interrupted_at_open(), std::vector<int64_t>{live});
  }

 private:
  std::unique_ptr<QTemporaryDir> dir_;
  std::string path_;
  std::unique_ptr<Database> db_;
  int64_t patient_ = 0;
};

QTEST_GUILESS_MAIN(SessionRepositoryTest)
#include "session_repository_test.moc"
