#pragma once
// Shared by the database benchmarks: a gait-like Sample with every field filled, a planned
// session to record into, a scratch file in /tmp, and the figure checks printed at the end.

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>

#include <benchmark/benchmark.h>

#include "core/metrics/sample.h"
#include "database/database.h"
#include "database/records.h"
#include "database/session_repository.h"

namespace exo::bench {

/// Sample number `i` of a session at `rate_hz`: hip and knee angles on a 1 s gait cycle, the
/// reference a little ahead, ZMP swaying about the support centre, a 40 N push on the right
/// thigh for 0.2 s every 5 s. Every field of Sample is set and changes from tick to tick.
inline Sample GaitSample(int64_t i, double rate_hz) {
  constexpr double kTwoPi = 2 * std::numbers::pi;
  Sample s;
  const double t = static_cast<double>(i) / rate_hz;
  s.time_s = t;
  s.phase = t - std::floor(t);
  for (std::size_t j = 0; j < s.q.size(); ++j) {
    // hips, then knees (ExoJoint order); right and left half a cycle apart
    const double amplitude = j < 2 ? 0.35 : 0.6;
    const double offset = (j % 2 == 0) ? 0.0 : std::numbers::pi;
    s.q_ref[j] = amplitude * std::sin(kTwoPi * s.phase + offset);
    s.q[j] = amplitude * 0.95 * std::sin(kTwoPi * s.phase + offset - 0.08);
    s.command[j] = s.q_ref[j] + 0.1 * (s.q_ref[j] - s.q[j]);
  }
  const double sway = 0.04 * std::sin(kTwoPi * t);
  s.support_centre = {0.5 * t + 0.01, sway * 0.2};
  s.zmp = {s.support_centre[0] + 0.02 * std::cos(kTwoPi * t), s.support_centre[1] + sway};
  s.cop = {s.zmp[0] - 0.003, s.zmp[1] + 0.002};
  s.zmp_support_scale = 0.3 + 0.5 * std::abs(std::sin(std::numbers::pi * t));
  s.zmp_margin_m = 0.05 * (1 - s.zmp_support_scale);
  s.xcom_margin_m = s.zmp_margin_m - 0.01;
  s.support_points = 4 + static_cast<int>(i % 5);
  s.pelvis_x_m = 0.5 * t;
  s.pelvis_z_m = 0.92 + 0.01 * std::sin(2 * kTwoPi * t);
  const bool pushed = std::fmod(t, 5.0) >= 1.0 && std::fmod(t, 5.0) < 1.2;
  const double f = pushed ? 40.0 : 2.0 + 0.5 * std::sin(kTwoPi * t);
  s.force = {f * 0.8, f * 0.1, -f * 0.59};
  s.force_n =
      std::sqrt(s.force[0] * s.force[0] + s.force[1] * s.force[1] + s.force[2] * s.force[2]);
  s.force_leg = pushed ? ForceLeg::kRightThigh : ForceLeg::kLeftShank;
  s.flags = (s.zmp_support_scale <= 1.0 ? kSampleBalanced | kSampleZmpInside : 0u) | (pushed ? kSamplePerturbed : 0u) |
            ((i % 97 == 0) ? kSampleAbnormal : 0u);
  return s;
}

/// Plans a simulated session of `duration_s` with `controller` on `db`; returns its id.
inline int64_t PlanSession(const Database& db, double duration_s,
                           const std::string& controller = "position", uint64_t seed = 1) {
  SessionPlan plan;
  plan.params.controller = controller;
  plan.params.mode = SessionMode::kSimulation;
  plan.params.duration_s = duration_s;
  plan.params.seed = seed;
  return SessionRepository(db).CreatePlanned(plan, "bench");
}

/// A database file in /tmp (with its -wal and -shm) removed on destruction.
class ScratchFile {
 public:
  explicit ScratchFile(const std::string& name)
      : path_("/tmp/exo_bench_" + std::to_string(::getpid()) + "_" + name + ".db") {
    Remove();
  }
  ~ScratchFile() { Remove(); }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  const std::string& path() const { return path_; }
  /// Size of the database file plus its WAL, MB.
  double SizeMb() const {
    std::error_code ec;
    double bytes = 0;
    for (const char* suffix : {"", "-wal"}) {
      const auto n = std::filesystem::file_size(path_ + suffix, ec);
      bytes += ec ? 0.0 : static_cast<double>(n);
    }
    return bytes / 1e6;
  }

 private:
  void Remove() const {
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm", "-journal", "-sessions.lock"}) {
      std::filesystem::remove(path_ + suffix, ec);
    }
  }
  std::string path_;
};

/// Prints one figure check ("FIGURE ... PASS|FAIL") to stderr; returns `ok`. The benchmark
/// executables exit non-zero when any check failed.
inline bool ReportFigure(bool ok, const std::string& what) {
  std::fprintf(stderr, "FIGURE %s: %s\n", ok ? "PASS" : "FAIL", what.c_str());
  return ok;
}

/// Set by a benchmark whose figure check failed; RunBenchmarks then exits non-zero.
inline bool& AnyFigureFailed() {
  static bool failed = false;
  return failed;
}

/// The benchmark executables' main: runs the benchmarks named on the command line; 1 on an
/// unknown argument or when any figure check failed, else 0.
inline int RunBenchmarks(int* argc, char** argv) {
  benchmark::Initialize(argc, argv);
  if (benchmark::ReportUnrecognizedArguments(*argc, argv)) {
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return AnyFigureFailed() ? 1 : 0;
}

}  // namespace exo::bench
