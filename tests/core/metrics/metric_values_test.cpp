// ToMetricValues: stable, unique names; values and units from SessionMetrics; undefined rows left
// out.
#include "core/metrics/metric_values.h"

#include <QtTest>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace {

exo::SessionMetrics Example() {
  exo::SessionMetrics m;
  m.samples = 601;
  m.duration_s = 12;
  m.support_pct = {10, 20, 30, 40, 50};
  m.cart_table_support_pct = {1, 2, 3, 4, 5};
  m.tracking_error_rad = {0.0995, 0.106, 0.1552, 0.1506};
  m.dtw.distance = {1, 2, 3, 4};
  m.dtw.window = 50;
  m.dtw.samples = 601;
  m.dtw_span = exo::TimeSpan{0.6, 3.5};
  m.dtw_span_result.distance = {0.5, 0.6148, 0.7, 0.8};
  m.dtw_span_result.samples = 146;
  m.imbalance_s = 3;
  m.falls = 1;
  m.abnormal_events = 4;
  m.abnormal_ticks = 40;
  m.peak_force_n = 55;
  m.above_threshold_events = 3;
  m.above_threshold_s = 0.62;
  exo::ForceResponse settled;
  settled.start_s = 3;
  settled.peak_n = 50;
  settled.settle_s = 0.25;
  settled.impulse_ns = 9;
  settled.settled = true;
  exo::ForceResponse open = settled;
  open.start_s = 7;
  open.peak_n = 30;
  open.settle_s = 0.1;
  open.settled = false;
  m.force_responses = {settled, open};
  m.distance_m = 9.6;
  m.mean_speed_mps = 0.8;
  m.gait_cycles = 10;
  return m;
}

const exo::MetricValue* Find(const std::vector<exo::MetricValue>& rows, const std::string& name) {
  for (const auto& r : rows) {
    if (r.name == name) {
      return &r;
    }
  }
  return nullptr;
}

}  // namespace

class MetricValuesTest : public QObject {
  Q_OBJECT

 private slots:
  void namesAreUniqueAndValuesDefined() {
    const auto rows = exo::ToMetricValues(Example());
    std::set<std::string> names;
    for (const auto& r : rows) {
      QVERIFY2(names.insert(r.name).second, r.name.c_str());
      QVERIFY2(std::isfinite(r.value), r.name.c_str());
      QVERIFY2(!r.unit.empty(), r.name.c_str());
    }
  }

  void rows_data() {
    QTest::addColumn<QString>("name");
    QTest::addColumn<double>("value");
    QTest::addColumn<QString>("unit");
    QTest::newRow("samples") << "samples" << 601.0 << "count";
    QTest::newRow("duration") << "duration" << 12.0 << "s";
    QTest::newRow("support 20") << "support_pct_20" << 10.0 << "%";
    QTest::newRow("support 100") << "support_pct_100" << 50.0 << "%";
    QTest::newRow("cart-table support 20") << "cart_table_support_pct_20" << 1.0 << "%";
    QTest::newRow("cart-table support 100") << "cart_table_support_pct_100" << 5.0 << "%";
    QTest::newRow("tracking rh") << "tracking_error_right_hip" << 0.0995 << "rad";
    QTest::newRow("tracking lk") << "tracking_error_left_knee" << 0.1506 << "rad";
    QTest::newRow("dtw lh") << "dtw_left_hip" << 2.0 << "rad";
    QTest::newRow("dtw band") << "dtw_band" << 50.0 << "samples";
    QTest::newRow("span lh") << "dtw_span_left_hip" << 0.6148 << "rad";
    QTest::newRow("span band full") << "dtw_span_band" << -1.0 << "samples";
    QTest::newRow("span t0") << "dtw_span_t0" << 0.6 << "s";
    QTest::newRow("span samples") << "dtw_span_samples" << 146.0 << "count";
    QTest::newRow("imbalance") << "time_in_imbalance" << 3.0 << "s";
    QTest::newRow("imbalance pct") << "imbalance_pct" << 25.0 << "%";
    QTest::newRow("falls") << "falls" << 1.0 << "count";
    QTest::newRow("abnormal events") << "abnormal_events" << 4.0 << "count";
    QTest::newRow("abnormal ticks") << "abnormal_ticks" << 40.0 << "count";
    QTest::newRow("peak force") << "peak_force" << 55.0 << "N";
    QTest::newRow("above threshold events") << "force_above_threshold_events" << 3.0 << "count";
    QTest::newRow("time above threshold") << "time_above_force_threshold" << 0.62 << "s";
    QTest::newRow("responses") << "force_responses" << 2.0 << "count";
    QTest::newRow("unsettled") << "force_responses_unsettled" << 1.0 << "count";
    QTest::newRow("peak mean") << "force_response_peak_mean" << 40.0 << "N";
    QTest::newRow("settle mean: settled only") << "force_response_settle_mean" << 0.25 << "s";
    QTest::newRow("episode 2 start") << "force_response_2_start" << 7.0 << "s";
    QTest::newRow("episode 1 impulse") << "force_response_1_impulse" << 9.0 << "N s";
    QTest::newRow("distance") << "distance" << 9.6 << "m";
    QTest::newRow("speed") << "mean_speed" << 0.8 << "m/s";
    QTest::newRow("cycles") << "gait_cycles" << 10.0 << "count";
    QTest::newRow("series dropped") << "series_dropped" << 0.0 << "count";
  }
  void rows() {
    QFETCH(QString, name);
    QFETCH(double, value);
    QFETCH(QString, unit);
    const auto rows = exo::ToMetricValues(Example());
    const exo::MetricValue* row = Find(rows, name.toStdString());
    QVERIFY2(row, qPrintable(name));
    QCOMPARE(row->value, value);
    QCOMPARE(QString::fromStdString(row->unit), unit);
  }

  void undefinedRowsAreLeftOut() {
    exo::SessionMetrics m = Example();
    auto rows = exo::ToMetricValues(m);
    QVERIFY(Find(rows, "force_response_1_settle"));
    QVERIFY(!Find(rows, "force_response_2_settle"));  // unsettled episode

    m.dtw_span_result = {};  // a span without samples
    rows = exo::ToMetricValues(m);
    QVERIFY(Find(rows, "dtw_span_samples"));
    QVERIFY(!Find(rows, "dtw_span_left_hip"));
    QVERIFY(!Find(rows, "dtw_span_band"));

    m.dtw_span.reset();  // no span asked for
    m.force_responses.clear();
    rows = exo::ToMetricValues(m);
    for (const auto& r : rows) {
      QVERIFY2(r.name.rfind("dtw_span", 0) != 0, r.name.c_str());
      QVERIFY2(r.name.rfind("force_response_", 0) != 0, r.name.c_str());
    }
    QCOMPARE(Find(rows, "force_responses")->value, 0.0);
  }
};

QTEST_GUILESS_MAIN(MetricValuesTest)
#include "metric_values_test.moc"
