// DTW of a session's joint angle against its reference (issue "Sessions", figure 3).
//
// Figure: DTW of two 2,000-sample series with a 10 % band (Sakoe-Chiba half-width 200 samples)
// in <= 2 ms. Series: a hip angle at 50 Hz (40 s, 1 s gait cycle) and its reference, measured
// 0.08 rad late, 5 % smaller, with noise. Each call is timed on its own, as wall time and as the
// thread's CPU time; the figure is checked on the median CPU time (this machine is shared with a
// training job, which inflates wall time by the share of the core we get), and both are printed.
// A full-matrix row (no band, 4 M cells) is there for comparison.
//
// Measured 2026-12-13 here (2 vCPU AMD EPYC shared with a training job, nice 10): band 200
// median 1.18 ms CPU / 1.18 ms wall (mean wall 2.5-4.4 ms with preemption); full matrix 6.5 ms CPU.
//
// Re-run: `nice -n 10 build-bench/bench/dtw_bench`.

#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "bench/database/bench_session.h"
#include "core/metrics/dtw.h"

namespace exo::bench {
namespace {

double ThreadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// args: samples, band in percent of the length (-1: no band)
void BM_Dtw(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int64_t band_pct = state.range(1);
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<double> measured(n), reference(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double phase = 2 * std::numbers::pi * static_cast<double>(i) / 50.0;
    reference[i] = 0.35 * std::sin(phase);
    measured[i] = 0.95 * 0.35 * std::sin(phase - 0.08) + noise(rng);
  }
  const std::optional<std::size_t> band =
      band_pct < 0 ? std::nullopt
                   : std::optional<std::size_t>(n * static_cast<std::size_t>(band_pct) / 100);
  std::vector<double> wall_ms, cpu_ms;
  wall_ms.reserve(static_cast<std::size_t>(state.max_iterations));
  cpu_ms.reserve(static_cast<std::size_t>(state.max_iterations));
  DtwResult result;
  for (auto _ : state) {
    const double c0 = ThreadCpuMs();
    const auto t0 = std::chrono::steady_clock::now();
    result = Dtw(measured, reference, band);
    // the struct, not result.distance: GCC 12 with DoNotOptimize(double&) (asm "+m,r") left
    // the counter below reading a timing value (cf. google/benchmark#903)
    benchmark::DoNotOptimize(result);
    wall_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    cpu_ms.push_back(ThreadCpuMs() - c0);
  }
  const double median_cpu = Median(cpu_ms);
  const double median_wall = Median(wall_ms);
  state.counters["median_cpu_ms"] = median_cpu;
  state.counters["median_wall_ms"] = median_wall;
  state.counters["min_wall_ms"] = *std::min_element(wall_ms.begin(), wall_ms.end());
  state.counters["window"] = result.window ? static_cast<double>(*result.window) : -1.0;
  state.counters["distance_rad"] = result.distance;
  if (band) {
    char what[200];
    std::snprintf(what, sizeof what,
                  "DTW %zu x %zu samples, band %zu (%lld %%): median %.3f ms CPU, %.3f ms wall "
                  "(goal <= 2 ms)",
                  n, n, *band, static_cast<long long>(band_pct), median_cpu, median_wall);
    if (!ReportFigure(median_cpu <= 2.0, what)) {
      AnyFigureFailed() = true;
      state.SkipWithError("DTW above 2 ms");
    }
  }
}
// fixed iteration counts: one run each, so each figure is checked and printed once
BENCHMARK(BM_Dtw)
    ->ArgNames({"samples", "band_pct"})
    ->Args({2000, 10})  // the figure
    ->Iterations(1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Dtw)
    ->ArgNames({"samples", "band_pct"})
    ->Args({2000, -1})  // full matrix, for comparison
    ->Iterations(50)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace exo::bench

int main(int argc, char** argv) {
  return exo::bench::RunBenchmarks(&argc, argv);
}
