// MetricsAccumulator and ComputeMetrics on constructed sessions; Push does not allocate.
#include "core/metrics/metrics_accumulator.h"

#include <QtTest>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>
#include <vector>

#include "core/metrics/dtw.h"

// counting global operator new: the accumulator's tick must not reach it
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1);
  }
  if (void* p = std::malloc(size ? size : 1)) {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

constexpr double kRate = 50;  // Hz
constexpr double kInf = std::numeric_limits<double>::infinity();

// walking-like session: 1.2 s gait cycles, lagging joints, perturbations at 3 s and 7 s
std::vector<exo::Sample> Session(double duration_s) {
  std::vector<exo::Sample> out;
  const int n = static_cast<int>(std::lround(duration_s * kRate));
  for (int i = 0; i <= n; ++i) {
    exo::Sample s;
    s.time_s = i / kRate;
    const double t = s.time_s;
    s.phase = std::fmod(t / 1.2, 1.0);
    for (std::size_t j = 0; j < exo::kExoJointCount; ++j) {
      s.q_ref[j] = 0.4 * std::sin(2 * M_PI * s.phase + j);
      s.q[j] = 0.4 * std::sin(2 * M_PI * s.phase + j - 0.2 * (j + 1)) + 0.01 * j;
    }
    s.zmp_support_scale = (i % 7 == 0) ? kInf : 0.15 * (i % 9);
    s.cop_support_scale = (i % 13 == 0) ? kInf : 0.1 * (i % 11);
    s.pelvis_x_m = 0.5 + 0.8 * t;
    const bool push = (t >= 3.0 && t < 3.2) || (t >= 7.0 && t < 7.1);
    const double since = t >= 7.0 ? t - 7.0 : t - 3.0;
    s.force_n = (t >= 3.0) ? 50 * std::exp(-since / 0.15) : 2.0;
    s.flags = (i % 5 == 0 ? 0u : exo::kSampleBalanced) | (push ? exo::kSamplePerturbed : 0u) |
              (i % 11 < 3 ? exo::kSampleAbnormal : 0u) | (i % 11 == 1 ? exo::kSampleCorrected : 0u);
    out.push_back(s);
  }
  return out;
}

}  // namespace

class MetricsAccumulatorTest : public QObject {
  Q_OBJECT

 private slots:
  void supportProportions() {
    // ten samples; 0.2 and 0.6 sit exactly on a level boundary (inside); inf, NaN: no support.
    // Table 11 (support_pct) counts the CoP's scale, cart_table_support_pct the cart-table
    // ZMP's: here the ZMP's are the CoP's reversed and doubled (exact), so the two shares differ
    const double scales[] = {
        0.1, 0.3, 0.6, 0.7, 0.9, 1.1, kInf, std::numeric_limits<double>::quiet_NaN(), 0.2, 1.0};
    std::vector<exo::Sample> samples;
    for (std::size_t i = 0; i < std::size(scales); ++i) {
      exo::Sample s;
      s.time_s = 0.1 * samples.size();
      s.cop_support_scale = scales[i];
      s.zmp_support_scale = 2 * scales[std::size(scales) - 1 - i];
      samples.push_back(s);
    }
    const exo::SessionMetrics m = exo::ComputeMetrics(samples);
    // CoP: <= 0.2: 0.1, 0.2; <= 0.4: + 0.3; <= 0.6: + 0.6; <= 0.8: + 0.7; <= 1: + 0.9, 1.0
    const double expected[] = {20, 30, 40, 50, 70};
    // ZMP (2 x): 2.0, 0.4, NaN, inf, 2.2, 1.8, 1.4, 1.2, 0.6, 0.2
    const double expected_cart_table[] = {10, 20, 30, 30, 30};
    for (std::size_t k = 0; k < exo::kSupportLevels.size(); ++k) {
      QCOMPARE(m.support_pct[k], expected[k]);
      QCOMPARE(m.cart_table_support_pct[k], expected_cart_table[k]);
    }
  }

  void aGaugeOnTheEdgeUpToRoundingIsInside() {
    // a sole on its edge: the CoP's gauge is 1 up to rounding (1 + 2e-14 measured); 1 + 1e-6
    // is 1 µm outside a 1 m domain
    std::vector<exo::Sample> samples(3);
    samples[0].cop_support_scale = 1.0 + 2e-14;
    samples[1].cop_support_scale = 0.2 + 1e-15;
    samples[2].cop_support_scale = 1.0 + 1e-6;
    for (std::size_t i = 0; i < samples.size(); ++i) samples[i].time_s = 0.1 * i;
    const exo::SessionMetrics m = exo::ComputeMetrics(samples);
    QVERIFY(std::abs(m.support_pct[0] - 100.0 / 3) < 1e-9);
    QVERIFY(std::abs(m.support_pct[4] - 200.0 / 3) < 1e-9);
  }

  void trackingErrorAndCounts() {
    const double offset[] = {0.1, -0.2, 0.05, 0.3};
    const bool abnormal[] = {0, 1, 1, 0, 1, 0, 0, 1, 1, 1};
    std::vector<exo::Sample> samples;
    for (int i = 0; i < 10; ++i) {
      exo::Sample s;
      s.time_s = 0.1 * i;
      for (std::size_t j = 0; j < exo::kExoJointCount; ++j) {
        s.q_ref[j] = 0.3 * i;
        // alternating sign: the mean of |error| is not the |mean| of the error
        s.q[j] = s.q_ref[j] + (i % 2 ? offset[j] : -offset[j]);
      }
      s.flags = (abnormal[i] ? exo::kSampleAbnormal : 0u) |
                (i == 3 || i == 4 ? 0u : exo::kSampleBalanced) |
                (i == 0 || i >= 8 ? exo::kSampleFallen : 0u) |
                (i == 2 || i == 5 || i == 6 || i == 7 ? exo::kSampleForceAboveThreshold : 0u);
      s.phase = std::fmod(0.3 * i, 1.0);  // wraps after samples 3 and 6 (0.9 -> 0.2, 1.8 -> 0.1)
      s.pelvis_x_m = 2.0 + 0.05 * i;
      s.force_n = i == 6 ? 42 : 1;
      samples.push_back(s);
    }
    const exo::SessionMetrics m = exo::ComputeMetrics(samples);
    QCOMPARE(m.samples, std::size_t{10});
    QCOMPARE(m.duration_s, 0.9);
    for (std::size_t j = 0; j < exo::kExoJointCount; ++j) {
      QVERIFY(std::abs(m.tracking_error_rad[j] - std::abs(offset[j])) < 1e-12);
    }
    QCOMPARE(m.abnormal_events, 3);
    QCOMPARE(m.abnormal_ticks, 6);
    QCOMPARE(m.falls, 2);  // on the first sample, and again from sample 8
    QVERIFY(std::abs(m.imbalance_s - 0.2) < 1e-12);
    // above the threshold: samples 2 and 5-7, each standing for the 0.1 s before it
    QCOMPARE(m.above_threshold_events, 2);
    QVERIFY(std::abs(m.above_threshold_s - 0.4) < 1e-12);
    QCOMPARE(m.gait_cycles, 2);
    QVERIFY(std::abs(m.distance_m - 0.45) < 1e-12);
    QVERIFY(std::abs(m.mean_speed_mps - 0.5) < 1e-12);
    QCOMPARE(m.peak_force_n, 42.0);
  }

  void dtwOverSessionAndSpan() {
    const auto samples = Session(12.0);
    const exo::SessionMetrics m = exo::ComputeMetrics(samples);  // band 1 s, span 0.6-3.5 s full
    QCOMPARE(m.dtw.samples, samples.size());
    QCOMPARE(m.dtw.window, std::optional<std::size_t>(50));  // 1 s at 50 Hz
    QCOMPARE(m.dtw_span_result.samples, std::size_t{146});   // 0.60, 0.62, ..., 3.50
    QVERIFY(!m.dtw_span_result.window);
    for (std::size_t j = 0; j < exo::kExoJointCount; ++j) {
      std::vector<double> q, ref, q_span, ref_span;
      double diagonal = 0;
      for (const auto& s : samples) {
        q.push_back(s.q[j]);
        ref.push_back(s.q_ref[j]);
        diagonal += std::abs(s.q[j] - s.q_ref[j]);
        if (s.time_s >= 0.6 && s.time_s <= 3.5) {
          q_span.push_back(s.q[j]);
          ref_span.push_back(s.q_ref[j]);
        }
      }
      QCOMPARE(m.dtw.distance[j], exo::Dtw(q, ref, 50).distance);
      QCOMPARE(m.dtw_span_result.distance[j], exo::Dtw(q_span, ref_span).distance);
      // warping absorbs the lag: well below the time-aligned sum (n * tracking error)
      QVERIFY(m.dtw.distance[j] < 0.7 * diagonal);
    }
  }

  void forceResponsesAndPerturbations() {
    const exo::SessionMetrics m = exo::ComputeMetrics(Session(12.0));
    QCOMPARE(m.force_responses.size(), std::size_t{2});
    QVERIFY(m.force_responses[0].settled && m.force_responses[1].settled);
    QCOMPARE(m.force_responses[0].start_s, 3.0);
    QCOMPARE(m.force_responses[0].peak_n, 50.0);
    // 50 exp(-t / 0.15) < 10 N after 0.15 ln 5 = 0.2414 s (the push lasts 0.2 s)
    QVERIFY(std::abs(m.force_responses[0].settle_s - 0.15 * std::log(5.0)) < 2e-3);
  }

  void accumulatorEqualsBatch() {
    const auto samples = Session(12.0);
    exo::MetricsAccumulator live(exo::MetricsAccumulator::CapacityFor(12.0, kRate));
    QVERIFY(live.capacity() >= samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
      QCOMPARE(live.Push(samples[i]), exo::MetricsAccumulator::PushStatus::kOk);
      if (i == samples.size() / 2) live.Finish();  // a progress report leaves the state alone
    }
    const exo::SessionMetrics batch = exo::ComputeMetrics(samples);
    QVERIFY(live.Finish() == batch);
    QVERIFY(batch.abnormal_events > 0 && batch.corrected_ticks > 0 && batch.imbalance_s > 0);
  }

  void fullSeriesAreCountedNotSilentlyDropped() {
    const auto samples = Session(12.0);
    exo::MetricsAccumulator small(100);
    int full = 0;
    for (const auto& s : samples) {
      full += small.Push(s) == exo::MetricsAccumulator::PushStatus::kSeriesFull;
    }
    const exo::SessionMetrics m = small.Finish();
    const exo::SessionMetrics all = exo::ComputeMetrics(samples);
    QCOMPARE(full, int(samples.size()) - 100);
    QCOMPARE(m.series_dropped, samples.size() - 100);
    QCOMPARE(m.dtw.samples, std::size_t{100});
    // the running sums still cover every sample
    QCOMPARE(m.samples, samples.size());
    QVERIFY(m.tracking_error_rad == all.tracking_error_rad);
    QVERIFY(m.support_pct == all.support_pct);
    QVERIFY(m.cart_table_support_pct == all.cart_table_support_pct);
    QVERIFY(m.force_responses == all.force_responses);
  }

  void pushDoesNotAllocate() {
    auto samples = Session(12.0);
    // more perturbations than reserved episodes, and more samples than the series hold
    for (auto& s : samples) {
      if (std::fmod(s.time_s, 1.0) < 0.05) {
        s.flags |= exo::kSamplePerturbed;
      }
    }
    exo::MetricsOptions options;
    options.max_force_responses = 3;
    exo::MetricsAccumulator accumulator(samples.size() / 2, options);
    g_allocations = 0;
    g_counting = true;
    for (const auto& s : samples) {
      accumulator.Push(s);
    }
    g_counting = false;
    QCOMPARE(g_allocations.load(), 0L);
    // the counter does see allocations (the test can fail)
    g_counting = true;
    const exo::SessionMetrics m = accumulator.Finish();
    g_counting = false;
    QVERIFY(g_allocations.load() > 0);
    QCOMPARE(m.force_responses.size(), std::size_t{3});
    QVERIFY(m.force_responses_dropped > 0);
  }

  void emptySession() {
    const exo::SessionMetrics m = exo::ComputeMetrics(std::vector<exo::Sample>{});
    QCOMPARE(m.samples, std::size_t{0});
    QCOMPARE(m.duration_s, 0.0);
    QCOMPARE(m.mean_speed_mps, 0.0);
    QVERIFY(m.force_responses.empty());
  }

  void badOptionsThrow_data() {
    QTest::addColumn<int>("which");
    QTest::newRow("negative session band") << 0;
    QTest::newRow("NaN span band") << 1;
    QTest::newRow("span t1 < t0") << 2;
    QTest::newRow("zero force threshold") << 3;
  }
  void badOptionsThrow() {
    QFETCH(int, which);
    exo::MetricsOptions o;
    if (which == 0) {
      o.session_dtw_band_s = -1;
    }
    if (which == 1) {
      o.span_dtw_band_s = std::numeric_limits<double>::quiet_NaN();
    }
    if (which == 2) {
      o.dtw_span = exo::TimeSpan{3.5, 0.6};
    }
    if (which == 3) {
      o.force.threshold_n = 0;
    }
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, exo::MetricsAccumulator(10, o));
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, exo::MetricsAccumulator::CapacityFor(-1, 30));
  }
};

QTEST_GUILESS_MAIN(MetricsAccumulatorTest)
#include "metrics_accumulator_test.moc"
