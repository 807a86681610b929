// The trial report's data model: Table 11 shares, tracking error and force response summarised
// per controller as mean ± sample sd (hand-computed), controller order, span coverage.
#include <QtTest>
#include <cmath>

#include "tests/ui/report/report_samples.h"
#include "ui/report/trial_comparison.h"

using exo::report::compareTrials;
using exo::report::Stat;
using exo::report::summarise;
using exo::test::SyntheticTrial;

class TrialComparisonTest : public QObject {
  Q_OBJECT

 private slots:
  void summariseSkipsNonFinite() {
    const Stat s = summarise({1.0, 2.0, NAN, 3.0, INFINITY});
    QCOMPARE(s.n, 3);
    QCOMPARE(s.mean, 2.0);
    QCOMPARE(s.sd, 1.0);
    const Stat one = summarise({4.0});
    QCOMPARE(one.n, 1);
    QCOMPARE(one.mean, 4.0);
    QVERIFY(std::isnan(one.sd));
    const Stat same = summarise({0.82, 0.82, 0.82});  // 3 x 0.82 / 3 != 0.82 in doubles
    QCOMPARE(same.mean, 0.82);
    QCOMPARE(same.sd, 0.0);
    QCOMPARE(summarise({}).n, 0);
    QVERIFY(std::isnan(summarise({}).mean));
  }

  // a trial recorded before the samples held the CoP's scale (schema 4) has no Table 11 on
  // foot pressure: it is left out of support_pct (n), but its cart-table ZMP's shares count
  void trialsWithoutFootPressureAreLeftOutOfTableEleven() {
    std::vector<exo::report::TrialInput> in;
    in.push_back(SyntheticTrial(1, "position", 50, 10, 20, 0.1));
    in.push_back(SyntheticTrial(2, "position", 50, 20, 10, 0.2));
    for (exo::Sample& s : in[1].samples) s.cop_support_scale = NAN;
    const auto c = compareTrials(std::move(in), exo::MetricsOptions{});
    QVERIFY(c.trials[0].foot_pressure && !c.trials[1].foot_pressure);
    const auto& p = c.controllers[0];
    QCOMPARE(p.support_pct[0].n, 1);
    QVERIFY(std::abs(p.support_pct[0].mean - 20) < 1e-9);
    QCOMPARE(p.cart_table_support_pct[4].n, 2);
    QVERIFY(std::abs(p.cart_table_support_pct[4].mean - 30) < 1e-9);
  }

  void groupsByControllerInThePapersOrder() {
    std::vector<exo::report::TrialInput> in;
    in.push_back(SyntheticTrial(7, "admittance", 50, 5, 5, 0.3, true));
    in.push_back(SyntheticTrial(3, "custom", 50, 0, 0, 0.0));
    in.push_back(SyntheticTrial(1, "position", 50, 10, 20, 0.1));
    in.push_back(SyntheticTrial(2, "position", 50, 20, 10, 0.2));
    // session 1 above the safety threshold for 5 samples at 50 Hz: 0.1 s; session 2 never
    for (int i = 20; i < 25; ++i) in[2].samples[i].flags |= exo::kSampleForceAboveThreshold;
    exo::MetricsOptions options;
    const auto c = compareTrials(std::move(in), options);
    QCOMPARE(int(c.trials.size()), 4);
    QCOMPARE(c.trials[0].session_id, int64_t{7});  // input order kept
    QCOMPARE(int(c.controllers.size()), 3);
    QCOMPARE(c.controllers[0].controller, std::string("position"));
    QCOMPARE(c.controllers[1].controller, std::string("admittance"));
    QCOMPARE(c.controllers[2].controller, std::string("custom"));
    QCOMPARE(c.plotTrial("position")->session_id, int64_t{1});

    const auto& p = c.controllers[0];
    QCOMPARE(p.sessions, (std::vector<int64_t>{1, 2}));
    // Table 11: 20 % domain 20 % and 40 % of the samples; 100 %: 60 % in both
    QCOMPARE(p.support_pct[0].n, 2);
    QVERIFY(std::abs(p.support_pct[0].mean - 30) < 1e-9);
    QVERIFY(std::abs(p.support_pct[0].sd - std::sqrt(200.0)) < 1e-9);
    QVERIFY(std::abs(p.support_pct[3].mean - 30) < 1e-9);
    QVERIFY(std::abs(p.support_pct[4].mean - 60) < 1e-9);
    QVERIFY(std::abs(p.support_pct[4].sd) < 1e-9);
    for (std::size_t e = 0; e < exo::kExoJointCount; ++e) {
      QVERIFY(std::abs(p.tracking_error_rad[e].mean - 0.15) < 1e-9);
      QVERIFY(std::abs(p.tracking_error_rad[e].sd - std::sqrt(0.005)) < 1e-9);
    }
    QCOMPARE(p.falls, 0);
    const auto& a = c.controllers[1];
    QCOMPARE(a.falls, 1);
    QVERIFY(std::abs(a.support_pct[0].mean - 10) < 1e-9);
    QVERIFY(std::abs(a.support_pct[4].mean - 20) < 1e-9);
    QCOMPARE(a.support_pct[4].n, 1);
    // the cart-table ZMP's shares are their own rows: position's trials have 10 and 20 of 50
    // samples in the 100 % polygon, none in the 20 %
    QCOMPARE(p.cart_table_support_pct[0].mean, 0.0);
    QVERIFY(std::abs(p.cart_table_support_pct[4].mean - 30) < 1e-9);
    QCOMPARE(p.cart_table_support_pct[4].n, 2);

    // force response: one episode per trial, peak 40 N, settled 0.15 s after the start
    QCOMPARE(p.episodes, 2);
    QCOMPARE(p.settled_episodes, 2);
    QVERIFY(std::abs(p.response_peak_n.mean - 40) < 1e-9);
    QVERIFY(std::abs(p.response_settle_s.mean - 0.15) < 1e-9);
    QVERIFY(std::abs(p.response_impulse_ns.mean - 4.86) < 1e-9);
    QVERIFY(std::abs(p.session_peak_force_n.mean - 40) < 1e-9);
    QCOMPARE(p.session_above_threshold_s.n, 2);
    QVERIFY(std::abs(p.session_above_threshold_s.mean - 0.05) < 1e-9);
    // DTW: whole session; the 0.6-3.5 s span is not covered by 1 s trials
    QVERIFY(c.dtw_window.has_value());
    QCOMPARE(p.dtw_rad[0].n, 2);
    QVERIFY(p.dtw_rad[0].mean > 0);
    QVERIFY(std::abs(p.dtw_per_sample_rad[0].mean * 50 - p.dtw_rad[0].mean) < 1e-9);
    QCOMPARE(p.dtw_span_rad[0].n, 0);
    QVERIFY(!c.trials[2].covers_span);
  }

  void spanDtwOfCoveringTrials() {
    std::vector<exo::report::TrialInput> in;
    in.push_back(SyntheticTrial(1, "position", 50, 10, 20, 0.1));
    in.push_back(SyntheticTrial(2, "position", 20, 10, 5, 0.1));  // ends at 0.38 s
    exo::MetricsOptions options;
    options.dtw_span = exo::TimeSpan{0.2, 0.8};
    const auto c = compareTrials(std::move(in), options);
    QVERIFY(c.trials[0].covers_span);
    QVERIFY(!c.trials[1].covers_span);
    QCOMPARE(c.controllers[0].dtw_span_rad[1].n, 1);
    // q = q_ref + 0.1 on 31 samples (0.20 ... 0.80 s): the diagonal path costs 3.1 at most
    QVERIFY(c.controllers[0].dtw_span_rad[1].mean > 0);
    QVERIFY(c.controllers[0].dtw_span_rad[1].mean <= 3.1 + 1e-9);
  }

  void rejectsNoTrials() {
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, compareTrials({}, exo::MetricsOptions{}));
  }
};

QTEST_APPLESS_MAIN(TrialComparisonTest)
#include "trial_comparison_test.moc"
