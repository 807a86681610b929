// SqliteRecorder: samples pushed from a control thread arrive in order with every field
// intact, the writer commits without waiting for Finish(), a stalled writer makes the bounded
// queue overflow and the overflow is counted and reported, and the session ends marked.

#include "database/sqlite_recorder.h"

#include <QTemporaryDir>
#include <QtTest>
#include <chrono>
#include <string>
#include <thread>

#include "database/database.h"
#include "database/sample_repository.h"
#include "database/session_repository.h"
#include "tests/database/test_support.h"

using namespace exo;
using namespace std::chrono_literals;
using exo::test::DbPath;
using exo::test::MakeParams;
using exo::test::MakeSample;

class SqliteRecorderTest : public QObject {
  Q_OBJECT

 private slots:
  void init() {
    dir_ = std::make_unique<QTemporaryDir>();
    path_ = DbPath(*dir_);
    db_ = std::make_unique<Database>(path_);
    SessionPlan plan;
    plan.params = MakeParams();
    session_ = SessionRepository(*db_).CreatePlanned(plan, "alice");
  }
  void cleanup() {
    db_.reset();
    dir_.reset();
  }

  void tenThousandSamplesFromAThreadArriveIntact() {
    constexpr int kCount = 10000;
    RecorderOptions options;
    options.sample_capacity = 16384;  // no overflow even if the writer is descheduled a while
    SqliteRecorder recorder(path_, session_, "bob", options);
    QCOMPARE(SessionRepository(*db_).Get(session_).status, SessionStatus::kRunning);
    int refused = 0;
    std::thread control([&recorder, &refused] {
      for (int i = 0; i < kCount; ++i) {
        refused += recorder.PushSample(MakeSample(i)) ? 0 : 1;
        if (i % 1000 == 0) {
          recorder.PushEvent(SessionEvent::Make(i * 0.01, EventType::kInfo, "tick", i));
        }
      }
    });
    control.join();
    const RecorderStats stats = recorder.Finish(SessionStatus::kCompleted, "done");
    QCOMPARE(refused, 0);
    QCOMPARE(recorder.overflow_count(), uint64_t{0});
    QCOMPARE(stats.samples_written, int64_t{kCount});
    QCOMPARE(stats.events_written, int64_t{10});
    QCOMPARE(stats.dropped_samples, int64_t{0});
    QVERIFY2(stats.last_error.empty(), stats.last_error.c_str());

    SampleRepository samples(*db_);
    const std::vector<Sample> read = samples.ReadSamples(session_);
    QCOMPARE(read.size(), std::size_t{kCount});
    for (int i = 0; i < kCount; ++i) {
      const std::string diff = exo::test::SampleDifference(read[i], MakeSample(i));
      QVERIFY2(diff.empty(), (std::to_string(i) + ": " + diff).c_str());
    }
    const std::vector<int64_t> ticks = samples.ReadTicks(session_);
    for (int i = 0; i < kCount; ++i) {
      QCOMPARE(ticks[i], int64_t{i});
    }
    const std::vector<SessionEvent> events = samples.ReadEvents(session_);
    QCOMPARE(events.size(), std::size_t{10});
    QCOMPARE(events[9].code, 9000);

    const SessionRecord r = SessionRepository(*db_).Get(session_);
    QCOMPARE(r.status, SessionStatus::kCompleted);
    QCOMPARE(r.run_by, std::string("bob"));
    QVERIFY(!r.ended_at.empty());
    QCOMPARE(r.dropped_samples, int64_t{0});
    QVERIFY(!SessionRunLock::IsHeld(db_->file_name(), session_));
  }

  // committed by the writer on its own, not only queued: another connection sees them before
  // Finish(). How soon (the commit interval) is a figure of bench/database/recorder_bench
  // (BM_CommitVisible), not asserted here; the 10 s are only the limit of a hang.
  void commitsWithoutFinish() {
    RecorderOptions options;
    options.commit_interval = 100ms;
    SqliteRecorder recorder(path_, session_, "bob", options);
    for (int i = 0; i < 50; ++i) {
      QVERIFY(recorder.PushSample(MakeSample(i)));
    }
    SampleRepository samples(*db_);
    const auto hang = std::chrono::steady_clock::now() + 10s;
    while (samples.CountSamples(session_) < 50 && std::chrono::steady_clock::now() < hang) {
      std::this_thread::sleep_for(5ms);
    }
    QCOMPARE(samples.CountSamples(session_), int64_t{50});
    QCOMPARE(recorder.samples_written(), uint64_t{50});
    QCOMPARE(SessionRepository(*db_).Get(session_).status, SessionStatus::kRunning);
    recorder.Finish(SessionStatus::kCompleted);
  }

  void stalledWriterOverflowIsCountedAndReported() {
    constexpr int kPushed = 400;
    RecorderOptions options;
    options.sample_capacity = 8;
    options.event_capacity = 4;
    SqliteRecorder recorder(path_, session_, "bob", options);
    int refused = 0;
    {
      // stall the writer: another connection holds the write lock
      Database blocker(path_);
      blocker.Exec("BEGIN IMMEDIATE");
      for (int i = 0; i < kPushed; ++i) {
        refused += recorder.PushSample(MakeSample(i)) ? 0 : 1;
        if (i % 40 == 0) {
          recorder.PushEvent(SessionEvent::Make(i * 0.01, EventType::kAbnormalCommand, "x"));
        }
        std::this_thread::sleep_for(1ms);
      }
      QVERIFY(recorder.overflow_count() > 0);
      blocker.Exec("COMMIT");
    }
    const RecorderStats stats = recorder.Finish(SessionStatus::kAborted, "stall test");
    QVERIFY2(refused >= kPushed - 2 * 8 - 1, std::to_string(refused).c_str());
    QCOMPARE(stats.dropped_samples, int64_t{refused});
    QCOMPARE(recorder.dropped_samples(), uint64_t(refused));
    QCOMPARE(stats.samples_written + stats.dropped_samples, int64_t{kPushed});
    QCOMPARE(recorder.overflow_count(), uint64_t(stats.dropped_samples + stats.dropped_events));

    SampleRepository samples(*db_);
    QCOMPARE(samples.CountSamples(session_), stats.samples_written);
    const std::vector<int64_t> ticks = samples.ReadTicks(session_);
    QVERIFY(ticks.back() < kPushed);
    QVERIFY(ticks.size() < std::size_t{kPushed});  // the gaps show where samples were dropped

    const SessionRecord r = SessionRepository(*db_).Get(session_);
    QCOMPARE(r.status, SessionStatus::kAborted);
    QCOMPARE(r.dropped_samples, stats.dropped_samples);
    QCOMPARE(r.dropped_events, stats.dropped_events);

    bool reported = false;
    for (const SessionEvent& e : samples.ReadEvents(session_)) {
      if (e.type == EventType::kFault && e.code == kRecorderOverflowCode) {
        reported = true;
        QVERIFY2(e.Message().find("recorder queue full") == 0, e.message.data());
        QVERIFY(e.value > 0 && e.value <= stats.dropped_samples);
      }
    }
    QVERIFY(reported);
  }

  void refusesSessionThatIsNotPlanned() {
    SessionRepository(*db_).MarkAborted(session_, "alice");
    try {
      SqliteRecorder recorder(path_, session_, "bob");
      QFAIL("recorded an aborted session");
    } catch (const DatabaseError& e) {
      QVERIFY2(QString(e.what()).contains("only a planned session"), e.what());
    }
    QVERIFY(!SessionRunLock::IsHeld(db_->file_name(), session_));
    RecorderOptions slow;
    slow.commit_interval = 1000ms;
    QVERIFY_THROWS_EXCEPTION(ValidationError, SqliteRecorder(path_, session_, "bob", slow));
  }

  void pushesAfterFinishAreRefusedAndCounted() {
    SqliteRecorder recorder(path_, session_, "bob");
    QVERIFY(recorder.PushSample(MakeSample(0)));
    recorder.Finish(SessionStatus::kCompleted);
    QVERIFY(!recorder.PushSample(MakeSample(1)));
    QVERIFY(!recorder.PushEvent(SessionEvent::Make(0, EventType::kInfo, "late")));
    QCOMPARE(recorder.overflow_count(), uint64_t{2});
    QVERIFY_THROWS_EXCEPTION(DatabaseError, recorder.Finish(SessionStatus::kCompleted));
    QCOMPARE(SampleRepository(*db_).CountSamples(session_), int64_t{1});
  }

  void destructionWithoutFinishAborts() {
    {
      SqliteRecorder recorder(path_, session_, "bob");
      QVERIFY(recorder.PushSample(MakeSample(0)));
    }
    QCOMPARE(SessionRepository(*db_).Get(session_).status, SessionStatus::kAborted);
    QCOMPARE(SampleRepository(*db_).CountSamples(session_), int64_t{1});
  }

 private:
  std::unique_ptr<QTemporaryDir> dir_;
  std::string path_;
  std::unique_ptr<Database> db_;
  int64_t session_ = 0;
};

QTEST_GUILESS_MAIN(SqliteRecorderTest)
#include "sqlite_recorder_test.moc"
