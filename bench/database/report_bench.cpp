// Trial comparison report from the database (issue "Sessions", figure 4).
//
// Figure: a 10-session comparison report in <= 5 s. Ten sessions of 20 s at 50 Hz (1,000 samples
// each, every Sample field set, a 0.2 s push every 5 s), four controllers, each recorded with
// SqliteRecorder into a real SQLite file in /tmp. A second, unchecked row (10 sessions of
// 10 minutes, 30,000 samples each) shows how it scales. Timed as exobalance-cli report does it,
// from the open database to both files on disk: report::loadTrials (sessions, samples, events),
// report::compareTrials (the metrics of every session recomputed from its samples, DTW with the
// default 1 s band and the 0.6-3.5 s span, summaries per controller), the CSV
// (report::comparisonCsv) and the PDF (report::writeComparisonPdf, QPainter on QPdfWriter,
// offscreen platform). Three runs; the figure is checked on the median wall time of the whole.
//
// Measured 2026-12-13 here (2 vCPU AMD EPYC shared with a training job, nice 10): 10 x 20 s
// 0.33-0.62 s wall (PDF 0.28-0.49 s, load 0.03-0.08 s, metrics 0.015 s), 0.16-0.22 s CPU;
// 10 x 10 min 8.8-10.8 s wall, 3.9-4.8 s CPU, of which the PDF 7-9 s wall (13 MB: it draws
// every sample).
//
// Re-run: `nice -n 10 build-bench/bench/report_bench`.

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <QGuiApplication>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/database/bench_session.h"
#include "database/sqlite_recorder.h"
#include "ui/report/report_csv.h"
#include "ui/report/report_pdf.h"
#include "ui/report/trial_loader.h"

namespace exo::bench {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kSessions = 10;
constexpr double kRateHz = 50;

double Seconds(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

double ProcessCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + t.tv_usec * 1e-6; };
  return s(u.ru_utime) + s(u.ru_stime);
}

// records the ten sessions; returns their ids
std::vector<int64_t> RecordSessions(const std::string& path, int64_t samples_per_session) {
  const char* controllers[] = {"position", "admittance", "bdmg", "optimal"};
  std::vector<int64_t> ids;
  Database db(path);
  for (int k = 0; k < kSessions; ++k) {
    const int64_t id = PlanSession(db, static_cast<double>(samples_per_session) / kRateHz,
                                   controllers[k % 4], static_cast<uint64_t>(k + 1));
    RecorderOptions options;
    // the whole session fits: pushed at once, nothing dropped
    options.sample_capacity = static_cast<std::size_t>(samples_per_session);
    SqliteRecorder recorder(path, id, "bench", options);
    for (int64_t i = 0; i < samples_per_session; ++i) {
      Sample s = GaitSample(i, kRateHz);
      for (std::size_t j = 0; j < s.q.size(); ++j) {
        s.q[j] += 0.01 * k * s.q_ref[j];  // trials differ a little
      }
      recorder.PushSample(s);
      if (i % 250 == 50) {
        recorder.PushEvent(SessionEvent::Make(s.time_s, EventType::kPerturbationStart, "push"));
      }
    }
    const RecorderStats stats = recorder.Finish(SessionStatus::kCompleted, "bench");
    if (stats.dropped_samples != 0 || stats.samples_written != samples_per_session) {
      throw std::runtime_error("report bench: session " + std::to_string(id) + " incomplete");
    }
    ids.push_back(id);
  }
  return ids;
}

// args: session length, s (at 50 Hz); checked (1: above 5 s fails the figure)
void BM_TenSessionReport(benchmark::State& state) {
  const int64_t samples_per_session = state.range(0) * static_cast<int64_t>(kRateHz);
  const bool checked = state.range(1) != 0;
  ScratchFile file("report");
  const std::vector<int64_t> ids = RecordSessions(file.path(), samples_per_session);
  const std::string pdf = file.path() + ".pdf";
  const std::string csv = file.path() + ".csv";
  std::vector<double> total_s, load_s, compare_s, csv_s, pdf_s, cpu_s;
  std::size_t pdf_bytes = 0, csv_bytes = 0;
  for (auto _ : state) {
    const double c0 = ProcessCpuSeconds();
    const auto t0 = Clock::now();
    Database db(file.path());
    std::vector<report::TrialInput> trials = report::loadTrials(db, ids);
    const auto t1 = Clock::now();
    const report::TrialComparison comparison =
        report::compareTrials(std::move(trials), MetricsOptions{});
    const auto t2 = Clock::now();
    report::ReportInfo info;
    info.database = db.path();
    info.generated_at = "2026-01-01T00:00:00Z";
    const std::string text = report::comparisonCsv(comparison, info);
    std::ofstream(csv, std::ios::binary) << text;
    const auto t3 = Clock::now();
    report::writeComparisonPdf(comparison, info, QString::fromStdString(pdf));
    const auto t4 = Clock::now();
    load_s.push_back(Seconds(t0, t1));
    compare_s.push_back(Seconds(t1, t2));
    csv_s.push_back(Seconds(t2, t3));
    pdf_s.push_back(Seconds(t3, t4));
    total_s.push_back(Seconds(t0, t4));
    cpu_s.push_back(ProcessCpuSeconds() - c0);
    csv_bytes = text.size();
  }
  {
    std::ifstream in(pdf, std::ios::binary | std::ios::ate);
    pdf_bytes = in ? static_cast<std::size_t>(in.tellg()) : 0;
  }
  std::remove(pdf.c_str());
  std::remove(csv.c_str());
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const double total = median(total_s);
  state.counters["total_s"] = total;
  state.counters["load_s"] = median(load_s);
  state.counters["compare_s"] = median(compare_s);
  state.counters["csv_s"] = median(csv_s);
  state.counters["pdf_s"] = median(pdf_s);
  state.counters["cpu_s"] = median(cpu_s);
  state.counters["pdf_kB"] = static_cast<double>(pdf_bytes) / 1e3;
  state.counters["csv_kB"] = static_cast<double>(csv_bytes) / 1e3;
  char what[240];
  std::snprintf(what, sizeof what,
                "%d-session report (%lld samples each): median %.2f s wall (load %.2f, compare "
                "%.2f, csv %.3f, pdf %.2f), %.2f s CPU (goal <= 5 s)",
                kSessions, static_cast<long long>(samples_per_session), total, median(load_s),
                median(compare_s), median(csv_s), median(pdf_s), median(cpu_s));
  const bool ok = total <= 5.0 && pdf_bytes > 0 && csv_bytes > 0;
  if (!checked) {
    std::fprintf(stderr, "UNCHECKED %s\n", what);
  } else if (!ReportFigure(ok, what)) {
    AnyFigureFailed() = true;
    state.SkipWithError("report above 5 s or not written");
  }
}
BENCHMARK(BM_TenSessionReport)
    ->ArgNames({"session_s", "checked"})
    ->Args({20, 1})   // the figure: 10 x 20 s
    ->Args({600, 0})  // 10 x 10 min, 30,000 samples each: how it scales
    ->Iterations(3)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace exo::bench

int main(int argc, char** argv) {
  // QPdfWriter needs a QGuiApplication; without a display the offscreen platform serves
  if (std::getenv("QT_QPA_PLATFORM") == nullptr) {
    setenv("QT_QPA_PLATFORM", "offscreen", 1);
  }
  int qt_argc = 1;
  char name[] = "report_bench";
  char* qt_argv[] = {name, nullptr};
  QGuiApplication app(qt_argc, qt_argv);
  return exo::bench::RunBenchmarks(&argc, argv);
}
