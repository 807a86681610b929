// Compliance response episodes on synthetic force traces with known answers.
#include "core/metrics/force_response.h"

#include <QtTest>
#include <cmath>
#include <functional>
#include <optional>
#include <vector>

namespace {

// force rises linearly to 60 N while a perturbation acts on [1.0, 1.2) s, then decays with
// tau = 0.1 s: crossing 10 N at 1.2 + tau ln 6, impulse 0.5*60*0.2 + 60 tau (1 - 1/6) = 11 N s
constexpr double kStart = 1.0, kEnd = 1.2, kPeak = 60, kTau = 0.1;

double Force(double t) {
  if (t < kStart) {
    return 0;
  }
  if (t < kEnd) {
    return kPeak * (t - kStart) / (kEnd - kStart);
  }
  return kPeak * std::exp(-(t - kEnd) / kTau);
}

exo::Sample At(double t, double force, bool perturbed) {
  exo::Sample s;
  s.time_s = t;
  s.force_n = force;
  s.force_leg = force > 0 ? exo::ForceLeg::kLeftThigh : exo::ForceLeg::kNone;
  s.flags = perturbed ? exo::kSamplePerturbed : 0u;
  return s;
}

std::vector<exo::ForceResponse> Run(exo::ForceResponseDetector& detector, double rate_hz,
                                    double duration_s,
                                    const std::function<exo::Sample(double)>& sample) {
  std::vector<exo::ForceResponse> out;
  const int n = static_cast<int>(std::lround(duration_s * rate_hz));
  for (int i = 0; i <= n; ++i) {
    if (auto r = detector.Push(sample(i / rate_hz))) {
      out.push_back(*r);
    }
  }
  return out;
}

}  // namespace

class ForceResponseTest : public QObject {
  Q_OBJECT

 private slots:
  void decayingForce_data() {
    QTest::addColumn<double>("rate_hz");
    QTest::addColumn<double>("tolerance");
    QTest::newRow("1 kHz") << 1000.0 << 1e-3;
    QTest::newRow("200 Hz") << 200.0 << 5e-3;
  }
  void decayingForce() {
    QFETCH(double, rate_hz);
    QFETCH(double, tolerance);
    exo::ForceResponseDetector detector;
    const auto responses = Run(detector, rate_hz, 3.0, [](double t) {
      return At(t, Force(t), t >= kStart && t < kEnd - 1e-9);
    });
    QCOMPARE(responses.size(), std::size_t{1});
    const exo::ForceResponse& r = responses[0];
    const double crossing = kEnd + kTau * std::log(kPeak / 10.0);
    QVERIFY(r.settled);
    QVERIFY(r.perturbed);
    QCOMPARE(r.start_s, kStart);
    QVERIFY2(std::abs(r.peak_n - kPeak) < kPeak * 0.02, qPrintable(QString::number(r.peak_n)));
    QVERIFY(std::abs(r.peak_time_s - kEnd) <= 1.0 / rate_hz + 1e-9);
    QVERIFY2(std::abs(r.settle_s - (crossing - kStart)) < tolerance,
             qPrintable(QString::number(r.settle_s, 'g', 10)));
    QVERIFY(std::abs(r.settle_after_peak_s - (crossing - r.peak_time_s)) < tolerance);
    QVERIFY2(std::abs(r.impulse_ns - 11.0) < 11.0 * tolerance,
             qPrintable(QString::number(r.impulse_ns, 'g', 10)));
    QCOMPARE(r.leg, exo::ForceLeg::kLeftThigh);
    QVERIFY(!detector.OpenEpisode());
  }

  void newPerturbationInterruptsTheResponse() {
    exo::ForceResponseDetector detector;
    // a second push at 1.25 s, while the force of the first is still above 10 N
    const auto responses = Run(detector, 1000, 3.0, [](double t) {
      const bool second = t >= 1.25 && t < 1.3;
      return At(t, Force(t) + (t >= 1.25 ? 30.0 * std::exp(-(t - 1.25) / kTau) : 0.0),
                (t >= kStart && t < kEnd - 1e-9) || second);
    });
    QCOMPARE(responses.size(), std::size_t{2});
    QVERIFY(!responses[0].settled);
    QVERIFY(std::abs(responses[0].settle_s - 0.249) < 1e-6);  // up to the sample before 1.25 s
    QVERIFY(responses[1].settled);
    QVERIFY(std::abs(responses[1].start_s - 1.25) < 1e-9);
  }

  void weakPerturbationSettlesWhenItEnds() {
    // the force never reaches 10 N: the episode ends with the perturbation
    exo::ForceResponseDetector detector;
    const auto responses = Run(detector, 100, 2.0, [](double t) {
      const bool on = t >= 0.5 && t < 0.8 - 1e-9;
      return At(t, on ? 4.0 : 0.0, on);
    });
    QCOMPARE(responses.size(), std::size_t{1});
    QVERIFY(responses[0].settled);
    QVERIFY(std::abs(responses[0].settle_s - 0.3) < 1e-9);
    QCOMPARE(responses[0].peak_n, 4.0);
  }

  void forceOnlyEpisodesNeedTheirTrigger_data() {
    QTest::addColumn<int>("trigger");
    QTest::addColumn<int>("episodes");
    QTest::newRow("perturbation only") << int(exo::ForceEpisodeTrigger::kPerturbation) << 0;
    QTest::newRow("perturbation or force")
        << int(exo::ForceEpisodeTrigger::kPerturbationOrForce) << 1;
  }
  void forceOnlyEpisodesNeedTheirTrigger() {
    QFETCH(int, trigger);
    QFETCH(int, episodes);
    exo::ForceResponseDetector detector({10.0, exo::ForceEpisodeTrigger(trigger)});
    // the wearer resists for 0.2 s: 25 N without any perturbation
    const auto responses = Run(detector, 100, 2.0, [](double t) {
      return At(t, (t >= 1.0 && t < 1.2 - 1e-9) ? 25.0 : 0.0, false);
    });
    QCOMPARE(int(responses.size()), episodes);
    if (episodes) {
      QVERIFY(!responses[0].perturbed);
      QCOMPARE(responses[0].peak_n, 25.0);
      // 25 N over 1.00..1.19 s, then linearly down to the 10 N crossing at 1.196 s
      QVERIFY(std::abs(responses[0].impulse_ns - (25.0 * 0.19 + 0.5 * 35.0 * 0.006)) < 1e-9);
    }
  }

  void sessionEndLeavesAnOpenEpisode() {
    exo::ForceResponseDetector detector;
    const auto responses = Run(detector, 100, 1.1, [](double t) {
      return At(t, Force(t), t >= kStart && t < kEnd - 1e-9);
    });
    QVERIFY(responses.empty());
    const auto open = detector.OpenEpisode();
    QVERIFY(open);
    QVERIFY(!open->settled);
    QVERIFY(std::abs(open->settle_s - 0.1) < 1e-9);
  }
};

QTEST_GUILESS_MAIN(ForceResponseTest)
#include "force_response_test.moc"
