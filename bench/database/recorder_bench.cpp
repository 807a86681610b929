// SqliteRecorder throughput (issue "Sessions", figures 1 and 2).
//
// Figure 1: the recorder sustains 1 kHz ticks with all channels for a 60-minute session without
// a drop. A 60-minute session at 1 kHz is 3.6 M samples (every Sample field set, time_s on the
// 1 kHz clock, one event per simulated second). Pacing the producer at 1 kHz would take an hour,
// so BM_RecorderPaced replays the session 20 times faster: the producer ticks at 20 kHz on
// absolute deadlines (sleep_until(next += 50 us), as the control loop does; late wake-ups catch
// up in a burst), 3.6 M samples in 3 minutes. Time is compressed, so the queue is scaled with it:
// 16,000 samples hold 0.8 s at 20 kHz, as the default 800 do at 1 kHz (the writer's stalls, not
// its average rate, are what overflow a queue: WAL checkpoints, a descheduled thread). The row
// fails (SkipWithError, "FIGURE FAIL", exit code 1) unless nothing was dropped and every tick
// 0 .. 3.6 M - 1 is in the file. A second checked row runs the real 1 kHz with the default queue
// for one minute. A third, unchecked row shows what the default queue alone tolerates at 20 kHz
// (40 ms of buffer); on a loaded machine it drops (measured here: batch commits up to ~90 ms,
// mostly the WAL auto-checkpoints run by the committing writer).
//
// BM_RecorderVsRawInserts measures the writer's sustained capacity: a producer that never lets
// the queue overflow (it pushes only while pushed - committed < queue capacity, so the queue can
// never be full) runs as fast as the writer commits, default queue; zero drops is checked. Goal:
// >= 10 kHz, ten times the 1 kHz it must sustain. In the same run, the same 3.6 M rows go into a
// fresh file through raw sqlite3 prepared-statement inserts (same INSERT, same schema, WAL and
// synchronous=NORMAL from Database), committed every 800 rows (the recorder's largest batch at
// the default queue): the ceiling, and the recorder's rate as a fraction of it (figure 2). Rates
// are per wall-clock second and per CPU second of the process (the recorder's includes the
// producer thread).
//
// Measured 2026-12-13 here (2 vCPU AMD EPYC, shared with a BDMG training job at nice 0 and other
// builds, load 7-9; bench at nice 10; SQLite 3.40, WAL): 20 kHz x 3.6 M with the 16,000 queue
// 0 dropped, backlog at most 7,597 (0.38 s), 1.18 GB file; 1 kHz x 60 s with the default queue
// 0 dropped, backlog at most 149; 20 kHz with the default queue (unchecked) 4-16 % dropped.
// Capacity 35.0 k samples/s (142.6 k per CPU second) against raw inserts 79.9 k rows/s (214.5 k
// per CPU second): recorder/raw 0.44 by wall clock, 0.66 by CPU (an earlier run: 30.3 k / 57.4 k).
// The writer idles between batches (10 ms poll, batch <= queue) and commits run the WAL
// checkpoints: without auto-checkpoint on its connection the batches over 40 ms fell from 54 to
// 1 of ~1,100 (experiment, not shipped).
//
// BM_CommitVisible: how soon pushed samples are committed (visible to another connection)
// without Finish(), against the commit interval (100 ms).
//
// Real SQLite files in /tmp (about 1.2 GB for 3.6 M samples), removed afterwards.
// Re-run: `nice -n 10 build-bench/bench/recorder_bench` (about 9 minutes; a quick check:
// `--benchmark_filter=samples:60000`).

#include <benchmark/benchmark.h>
#include <sqlite3.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bench/database/bench_session.h"
#include "database/sample_repository.h"
#include "database/sqlite_recorder.h"

namespace exo::bench {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kSessionRateHz = 1000;  // the simulated session's tick rate (time_s)

bool Check(bool ok, const std::string& what) {
  if (!ReportFigure(ok, what)) {
    AnyFigureFailed() = true;
  }
  return ok;
}

double ProcessCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + t.tv_usec * 1e-6; };
  return s(u.ru_utime) + s(u.ru_stime);
}

struct RecorderRun {
  int64_t pushed = 0;
  RecorderStats stats;
  double wall_s = 0;     // constructor to Finish() returned
  double produce_s = 0;  // the producer's loop
  double cpu_s = 0;      // whole process (producer + writer)
  double max_late_ms = 0;
  int64_t max_backlog = 0;  // pushed - committed - dropped (queued or in the batch), at most
  int64_t stored = 0, first_tick = -1, last_tick = -1;
  double file_mb = 0;
};

// Records `count` samples into a fresh file. rate_hz > 0: paced on absolute deadlines;
// rate_hz == 0: as fast as the writer commits without letting the queue overflow.
RecorderRun Record(int64_t count, double rate_hz, std::size_t capacity) {
  ScratchFile file("recorder");
  int64_t session = 0;
  {
    Database db(file.path());
    session = PlanSession(db, static_cast<double>(count) / kSessionRateHz);
  }
  RecorderRun run;
  RecorderOptions options;
  options.sample_capacity = capacity;
  const double cpu0 = ProcessCpuSeconds();
  const auto start = Clock::now();
  {
    SqliteRecorder recorder(file.path(), session, "bench", options);
    std::thread producer([&] {
      const auto period = std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(rate_hz > 0 ? 1.0 / rate_hz : 0.0));
      const auto t0 = Clock::now();
      auto next = t0;
      for (int64_t i = 0; i < count; ++i) {
        const Sample s = GaitSample(i, kSessionRateHz);
        if (rate_hz > 0) {
          next += period;
          std::this_thread::sleep_until(next);
          const double late =
              std::chrono::duration<double, std::milli>(Clock::now() - next).count();
          run.max_late_ms = std::max(run.max_late_ms, late);
        } else {
          while (i - static_cast<int64_t>(recorder.samples_written()) >=
                 static_cast<int64_t>(capacity)) {
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
          }
        }
        recorder.PushSample(s);
        if (i % 1000 == 0) {
          recorder.PushEvent(SessionEvent::Make(s.time_s, EventType::kInfo, "bench second",
                                                static_cast<int32_t>(i / 1000)));
        }
        const auto settled = recorder.samples_written() + recorder.dropped_samples();
        run.max_backlog = std::max(run.max_backlog, i + 1 - static_cast<int64_t>(settled));
      }
      run.produce_s = std::chrono::duration<double>(Clock::now() - t0).count();
    });
    producer.join();
    run.pushed = count;
    run.stats = recorder.Finish(SessionStatus::kCompleted, "bench");
  }
  run.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  run.cpu_s = ProcessCpuSeconds() - cpu0;

  Database db(file.path());
  Statement q =
      db.Prepare("SELECT COUNT(*), MIN(tick), MAX(tick) FROM samples WHERE session_id = ?");
  q.Bind(1, session);
  if (q.Step()) {
    run.stored = q.Int64(0);
    run.first_tick = q.Int64(1);
    run.last_tick = q.Int64(2);
  }
  run.file_mb = file.SizeMb();
  return run;
}

bool Complete(const RecorderRun& r) {
  return r.stats.dropped_samples == 0 && r.stats.dropped_events == 0 && r.stored == r.pushed &&
         r.stats.samples_written == r.pushed && r.first_tick == 0 && r.last_tick == r.pushed - 1 &&
         r.stats.last_error.empty();
}

std::string Describe(const RecorderRun& r) {
  char text[256];
  std::snprintf(
      text, sizeof text,
      "%lld pushed, %lld stored (ticks %lld..%lld), dropped %lld samples / %lld events%s%s",
      static_cast<long long>(r.pushed), static_cast<long long>(r.stored),
      static_cast<long long>(r.first_tick), static_cast<long long>(r.last_tick),
      static_cast<long long>(r.stats.dropped_samples),
      static_cast<long long>(r.stats.dropped_events),
      r.stats.last_error.empty() ? "" : ", error: ", r.stats.last_error.c_str());
  return text;
}

// args: producer rate (Hz), samples, queue capacity, checked (1: drops fail the figure)
void BM_RecorderPaced(benchmark::State& state) {
  const double rate_hz = static_cast<double>(state.range(0));
  const int64_t count = state.range(1);
  const auto capacity = static_cast<std::size_t>(state.range(2));
  const bool checked = state.range(3) != 0;
  RecorderRun r;
  for (auto _ : state) {
    r = Record(count, rate_hz, capacity);
  }
  state.counters["pace_hz"] = rate_hz;
  state.counters["achieved_hz"] = static_cast<double>(r.pushed) / r.produce_s;
  state.counters["samples"] = static_cast<double>(r.pushed);
  state.counters["stored"] = static_cast<double>(r.stored);
  state.counters["dropped"] = static_cast<double>(r.stats.dropped_samples);
  state.counters["dropped_events"] = static_cast<double>(r.stats.dropped_events);
  state.counters["max_backlog"] = static_cast<double>(r.max_backlog);
  state.counters["max_late_ms"] = r.max_late_ms;
  state.counters["cpu_s"] = r.cpu_s;
  state.counters["file_MB"] = r.file_mb;
  char what[200];
  std::snprintf(what, sizeof what,
                "recorder paced at %.0f Hz, %.0f s of 1 kHz session, queue %zu (%.2f s), "
                "drops == 0: ",
                rate_hz, static_cast<double>(count) / kSessionRateHz, capacity,
                static_cast<double>(capacity) / rate_hz);
  if (!checked) {
    std::fprintf(stderr, "UNCHECKED %s%s\n", what, Describe(r).c_str());
  } else if (!Check(Complete(r), what + Describe(r))) {
    state.SkipWithError(("dropped or missing samples: " + Describe(r)).c_str());
  }
}
BENCHMARK(BM_RecorderPaced)
    ->ArgNames({"pace_hz", "samples", "queue", "checked"})
    ->Args({20000, 3600000, 16000, 1})  // the 60-minute session 20x faster, 0.8 s of queue
    ->Args({1000, 60000, 800, 1})       // one minute at the real rate, default queue
    ->Args({20000, 600000, 800, 0})     // 30 s at 20 kHz with the default queue (40 ms)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

// raw sqlite3 inserts of samples 0 .. rows-1 of one session, committed every `batch` rows
struct RawRun {
  double wall_s = 0, cpu_s = 0;
};

RawRun RawInserts(int64_t rows, int64_t batch) {
  ScratchFile file("raw");
  Database db(file.path());  // the schema, WAL, synchronous=NORMAL, foreign keys
  const int64_t session = PlanSession(db, static_cast<double>(rows) / kSessionRateHz);
  sqlite3* h = db.handle();
  const char* sql =
      "INSERT INTO samples (session_id, tick, time_s, phase, "
      "q_right_hip, q_left_hip, q_right_knee, q_left_knee, "
      "q_ref_right_hip, q_ref_left_hip, q_ref_right_knee, q_ref_left_knee, "
      "command_right_hip, command_left_hip, command_right_knee, command_left_knee, "
      "zmp_x, zmp_y, cop_x, cop_y, support_centre_x, support_centre_y, "
      "zmp_support_scale, zmp_margin_m, xcom_margin_m, support_points, pelvis_x_m, pelvis_z_m, "
      "force_x_n, force_y_n, force_z_n, force_n, force_leg, flags) VALUES "
      "(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
      "?, ?, ?, ?)";
  sqlite3_stmt* insert = nullptr;
  auto fail = [h](const char* what) {
    throw std::runtime_error(std::string("raw inserts: ") + what + ": " + sqlite3_errmsg(h));
  };
  if (sqlite3_prepare_v2(h, sql, -1, &insert, nullptr) != SQLITE_OK) {
    fail("prepare");
  }
  auto exec = [&](const char* statement) {
    if (sqlite3_exec(h, statement, nullptr, nullptr, nullptr) != SQLITE_OK) {
      fail(statement);
    }
  };
  const double cpu0 = ProcessCpuSeconds();
  const auto start = Clock::now();
  exec("BEGIN IMMEDIATE");
  for (int64_t i = 0; i < rows; ++i) {
    const Sample s = GaitSample(i, kSessionRateHz);
    int k = 1;
    auto real = [&](double v) { sqlite3_bind_double(insert, k++, v); };
    sqlite3_bind_int64(insert, k++, session);
    sqlite3_bind_int64(insert, k++, i);
    real(s.time_s);
    real(s.phase);
    for (const auto* joints : {&s.q, &s.q_ref, &s.command}) {
      for (double v : *joints) {
        real(v);
      }
    }
    for (const auto* pair : {&s.zmp, &s.cop, &s.support_centre}) {
      real((*pair)[0]);
      real((*pair)[1]);
    }
    real(s.zmp_support_scale);
    real(s.zmp_margin_m);
    real(s.xcom_margin_m);
    sqlite3_bind_int64(insert, k++, s.support_points);
    real(s.pelvis_x_m);
    real(s.pelvis_z_m);
    for (double v : s.force) {
      real(v);
    }
    real(s.force_n);
    sqlite3_bind_int64(insert, k++, static_cast<int>(s.force_leg));
    sqlite3_bind_int64(insert, k++, s.flags);
    if (sqlite3_step(insert) != SQLITE_DONE) {
      fail("step");
    }
    sqlite3_reset(insert);
    if ((i + 1) % batch == 0) {
      exec("COMMIT");
      exec("BEGIN IMMEDIATE");
    }
  }
  exec("COMMIT");
  RawRun run;
  run.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  run.cpu_s = ProcessCpuSeconds() - cpu0;
  sqlite3_finalize(insert);
  return run;
}

// args: rows, raw batch
void BM_RecorderVsRawInserts(benchmark::State& state) {
  const int64_t rows = state.range(0);
  const int64_t batch = state.range(1);
  const std::size_t kDefaultQueue = RecorderOptions{}.sample_capacity;
  RecorderRun r;
  RawRun raw;
  for (auto _ : state) {
    r = Record(rows, 0, kDefaultQueue);
    raw = RawInserts(rows, batch);
  }
  const double recorder_hz = static_cast<double>(r.pushed) / r.wall_s;
  const double raw_hz = static_cast<double>(rows) / raw.wall_s;
  state.counters["recorder_per_s"] = recorder_hz;
  state.counters["raw_per_s"] = raw_hz;
  state.counters["recorder/raw"] = recorder_hz / raw_hz;
  state.counters["recorder_per_cpu_s"] = static_cast<double>(r.pushed) / r.cpu_s;
  state.counters["raw_per_cpu_s"] = static_cast<double>(rows) / raw.cpu_s;
  state.counters["dropped"] = static_cast<double>(r.stats.dropped_samples);
  state.counters["max_backlog"] = static_cast<double>(r.max_backlog);
  char what[256];
  std::snprintf(what, sizeof what,
                "recorder capacity %.0f samples/s (goal >= 10000, 10x of 1 kHz), queue %zu, "
                "drops == 0; raw prepared inserts (batch %lld) %.0f rows/s, recorder/raw = %.2f: ",
                recorder_hz, kDefaultQueue, static_cast<long long>(batch), raw_hz,
                recorder_hz / raw_hz);
  if (!Check(Complete(r) && recorder_hz >= 10000, what + Describe(r))) {
    state.SkipWithError(("recorder below its figure: " + Describe(r)).c_str());
  }
}
BENCHMARK(BM_RecorderVsRawInserts)
    ->ArgNames({"rows", "raw_batch"})
    ->Args({3600000, 800})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

// How soon another connection sees what was pushed, without Finish(): 50 samples pushed at
// once, then polled every millisecond from a second connection; 20 rounds, each on a fresh
// recorder. Figure: the median within the commit interval plus 50 ms (the writer polls its
// queue every 10 ms and commits at the interval); the longest is reported, not checked (a
// descheduled writer). Was sqlite_recorder_test's wall-clock assertion (< 750 ms).
void BM_CommitVisible(benchmark::State& state) {
  constexpr int kRounds = 20, kSamples = 50;
  RecorderOptions options;
  options.commit_interval = std::chrono::milliseconds(100);
  std::vector<double> waits;
  for (auto _ : state) {
    for (int round = 0; round < kRounds; ++round) {
      ScratchFile file("commit");
      Database db(file.path());
      const int64_t session = PlanSession(db, 1);
      SqliteRecorder recorder(file.path(), session, "bench", options);
      SampleRepository samples(db);
      const auto start = Clock::now();
      for (int i = 0; i < kSamples; ++i) recorder.PushSample(GaitSample(i, kSessionRateHz));
      while (samples.CountSamples(session) < kSamples &&
             Clock::now() - start < std::chrono::seconds(10)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      waits.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
      recorder.Finish(SessionStatus::kCompleted, "bench");
    }
  }
  std::sort(waits.begin(), waits.end());
  const double median = waits[waits.size() / 2], longest = waits.back();
  state.counters["median_ms"] = median;
  state.counters["max_ms"] = longest;
  const double limit = static_cast<double>(options.commit_interval.count()) + 50;
  char what[160];
  std::snprintf(what, sizeof what,
                "pushed samples visible to another connection: median %.1f ms <= %.0f ms "
                "(max %.1f ms): ",
                median, limit, longest);
  if (!Check(median <= limit, what)) state.SkipWithError("commits later than the interval");
}
BENCHMARK(BM_CommitVisible)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace exo::bench

int main(int argc, char** argv) {
  return exo::bench::RunBenchmarks(&argc, argv);
}
