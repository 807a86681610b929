// "b must carry information" (DESIGN.md): b = 0 during the second before at least 90 % of
// falls, and b = 0 in under 10 % of the samples of an unperturbed session that stays up.
//
// Falls: the shipped model standing in quiet stance (PD-held, sim_test_support.h), pushed over in
// 28 seeded ways (direction, magnitude, segment, instant, duration), plus pushed walking. The
// unperturbed criterion is measured here on standing: under whole-body position control of the
// reference the walking model falls within about 1 s (an open-loop humanoid), so its share
// is reported, not asserted (see the qInfo lines). Steady walking is the shipped BDMG's:
// tests/app/shipped_model_test.cpp asserts b = 0 in under 10 % of it (evaluate's b_information
// measures it over 20 episodes). b is one-step capturability (core/control/balance_flag.h);
// until session 6 it was "cart-table ZMP inside the polygon", 0 in 98 % of that walk.
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/control/observation.h"
#include "core/sim/exo_simulation.h"
#include "core/sim/protocol.h"
#include "tests/core/sim/sim_test_support.h"

using namespace exo;

namespace {

constexpr int kStandingSeeds = 28;
constexpr int kWalkingSeeds = 8;
constexpr double kWindowS = 1.0;  // "the second before"

struct Trace {
  std::vector<double> t;
  std::vector<bool> b;
  bool fell = false;
  double t_fall = 0;
};

// runs under whole-body position control of the reference (walking clip or standing pose)
// until the fall or max_s; records b of every tick before the fall
Trace Run(ExoSimulation& sim, double max_s) {
  Trace tr;
  JointTargets targets;
  while (sim.Time() < max_s - 1e-9) {
    ReferenceTargets(sim.Reference(), &targets);
    const TickStatus s = sim.Step(targets);
    if (s == TickStatus::kNonFinite) {
      qWarning("non-finite state at %.2f s", sim.Time());
      break;
    }
    if (s == TickStatus::kFallen) {
      tr.fell = true;
      tr.t_fall = sim.Time();
      break;
    }
    tr.t.push_back(sim.Time());
    tr.b.push_back(sim.Balance().balanced);
  }
  return tr;
}

// b = 0 on some tick of [t_fall - 1 s, t_fall); the warning's lead: how long before the fall
// the last uninterrupted b = 0 stretch began (0 if b = 1 on the last tick)
bool WarnedBeforeFall(const Trace& tr, double* lead) {
  bool warned = false;
  *lead = 0;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    if (tr.t[i] >= tr.t_fall - kWindowS - 1e-9 && !tr.b[i]) warned = true;
  }
  for (std::size_t i = tr.t.size(); i-- > 0 && !tr.b[i];) *lead = tr.t_fall - tr.t[i];
  return warned;
}

double ShareB0(const Trace& tr) {
  if (tr.b.empty()) return 0;
  return static_cast<double>(std::count(tr.b.begin(), tr.b.end(), false)) / tr.b.size();
}

// one seeded push: direction and duration from the test's generator, magnitude, instant and
// segment drawn by the protocol's scheduler from the same seed
Protocol PushProtocol(uint64_t seed, double at_lo, double at_hi, double mag_lo, double mag_hi) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  const double heading = 2 * M_PI * unit(rng);
  const double vertical = 0.4 * unit(rng) - 0.2;
  const double duration = 0.2 + 0.2 * unit(rng);
  char json[1024];
  std::snprintf(json, sizeof(json),
                R"({"name": "seeded push %llu", "events": [{"trigger": {"type": "time", "at_s": [%g, %g]},
                    "segment": ["pelvis", "right_thigh", "left_thigh", "right_shank", "left_shank"],
                    "kind": "push", "magnitude_n": [%g, %g], "direction": [%.6f, %.6f, %.6f],
                    "duration_s": %.3f}]})",
                static_cast<unsigned long long>(seed), at_lo, at_hi, mag_lo, mag_hi, std::cos(heading),
                std::sin(heading), vertical, duration);
  return Protocol::FromJson(json);
}

QString Describe(const ExoSimulation& sim) {
  const ResolvedPerturbation& r = sim.Scheduler().Events()[0];
  return QString("%1 N on %2 at %3 s for %4 s, direction (%5, %6, %7)")
      .arg(r.magnitude_n, 0, 'f', 0)
      .arg(SegmentName(r.segment))
      .arg(r.at_s, 0, 'f', 2)
      .arg(r.event.duration_s, 0, 'f', 2)
      .arg(r.event.direction.x(), 0, 'f', 2)
      .arg(r.event.direction.y(), 0, 'f', 2)
      .arg(r.event.direction.z(), 0, 'f', 2);
}

}  // namespace

class BInformationTest : public QObject {
  Q_OBJECT
 private slots:
  void bIsZeroBeforeFalls() {
    int falls = 0, warned = 0, standing_falls = 0, standing_warned = 0;
    std::vector<double> leads;
    QStringList unwarned;
    // standing, pushed over
    ExoSimulation standing(SimConfig{}, test::StandingGait(test::kQuietStanceLean));
    for (uint64_t seed = 1; seed <= kStandingSeeds; ++seed) {
      standing.SetProtocol(PushProtocol(seed, 0.3, 1.0, 400, 800), seed);
      standing.Reset(0);
      const Trace tr = Run(standing, 4.0);
      if (!tr.fell) {
        qInfo("standing seed %llu: stayed up (%s)", static_cast<unsigned long long>(seed), qPrintable(Describe(standing)));
        continue;
      }
      ++falls;
      ++standing_falls;
      double lead = 0;
      if (WarnedBeforeFall(tr, &lead)) {
        ++warned;
        ++standing_warned;
      } else {
        unwarned << QString("standing seed %1 (%2)").arg(seed).arg(Describe(standing));
      }
      leads.push_back(lead);
    }
    // walking under position control of the reference, pushed early in the session
    ExoSimulation walking(SimConfig{}, test::WalkingGait());
    int walking_falls = 0;
    for (uint64_t seed = 101; seed < 101 + kWalkingSeeds; ++seed) {
      walking.SetProtocol(PushProtocol(seed, 0.05, 0.3, 150, 400), seed);
      std::mt19937_64 phase_rng(seed);
      walking.Reset(std::uniform_real_distribution<double>(0, 1)(phase_rng));  // a random start phase
      const Trace tr = Run(walking, 4.0);
      if (!tr.fell) continue;
      ++falls;
      ++walking_falls;
      double lead = 0;
      if (WarnedBeforeFall(tr, &lead)) {
        ++warned;
      } else {
        unwarned << QString("walking seed %1 (%2)").arg(seed).arg(Describe(walking));
      }
    }
    std::sort(leads.begin(), leads.end());
    const double median_lead = leads.empty() ? 0 : leads[leads.size() / 2];
    qInfo("falls: %d standing (of %d seeds), %d walking; b = 0 in the second before %d of %d falls "
          "(%.0f %%); standing: %d of %d; median lead of the standing warnings %.2f s",
          standing_falls, kStandingSeeds, walking_falls, warned, falls, 100.0 * warned / std::max(falls, 1),
          standing_warned, standing_falls, median_lead);
    for (const QString& u : unwarned) qInfo("no warning: %s", qPrintable(u));
    QVERIFY2(standing_falls >= 20, qPrintable(QString("only %1 of %2 pushes toppled the model").arg(standing_falls).arg(kStandingSeeds)));
    QVERIFY2(warned >= 0.9 * falls, qPrintable(QString("%1 of %2 falls warned").arg(warned).arg(falls)));
    QVERIFY2(standing_warned >= 0.9 * standing_falls,
             qPrintable(QString("%1 of %2 standing falls warned").arg(standing_warned).arg(standing_falls)));
    // a warning worth the name comes ahead of the fall, not on its last tick
    QVERIFY2(median_lead >= 0.2, qPrintable(QString("median lead %1 s").arg(median_lead)));
  }

  void bIsRarelyZeroWhileStanding_data() {
    QTest::addColumn<double>("lean");
    QTest::addColumn<double>("friction");
    QTest::addColumn<double>("bws");
    QTest::newRow("neutral pose, friction 1.0") << 0.0 << 1.0 << 0.0;
    QTest::newRow("quiet stance, friction 1.0") << test::kQuietStanceLean << 1.0 << 0.0;
    QTest::newRow("quiet stance, friction 1.7") << test::kQuietStanceLean << 1.7 << 0.0;
    QTest::newRow("quiet stance, body-weight support 30 %") << test::kQuietStanceLean << 1.0 << 0.3;
  }
  void bIsRarelyZeroWhileStanding() {
    QFETCH(double, lean);
    QFETCH(double, friction);
    QFETCH(double, bws);
    SimConfig c;
    c.friction = friction;
    c.body_weight_support = bws;
    ExoSimulation sim(c, test::StandingGait(lean));
    const Trace tr = Run(sim, 10.0);
    QVERIFY2(!tr.fell, qPrintable(QString("fell at %1 s").arg(tr.t_fall)));
    QCOMPARE(tr.b.size(), std::size_t{500});
    const double share = ShareB0(tr);
    qInfo("standing 10 s: b = 0 in %.1f %% of %zu samples", 100 * share, tr.b.size());
    QVERIFY2(share < 0.10, qPrintable(QString("b = 0 in %1 % of the samples").arg(100 * share)));
    // b is not constant either: the first ticks fall the 1 cm reset lift onto the floor
    QVERIFY(share > 0);
  }

  // Reported: the neutral pose is marginal (CoM 3 cm from the heel edge, no balance feedback).
  void neutralPoseMarginIsReported() {
    for (double friction : {1.0, 1.7}) {
      SimConfig c;
      c.friction = friction;
      ExoSimulation sim(c, test::StandingGait(0.0));
      const Trace tr = Run(sim, 10.0);
      qInfo("neutral pose, friction %.1f: %s", friction,
            tr.fell ? qPrintable(QString("tips over backward at %1 s").arg(tr.t_fall)) : "stands 10 s");
    }
  }

  // Reported, not asserted: the walking model under position control falls within ~1 s, so it
  // has no steady walking to measure (the BDMG's is, in shipped_model_test).
  void walkingShareIsReported() {
    ExoSimulation sim(SimConfig{}, test::WalkingGait());
    std::size_t samples = 0, zeros = 0;
    double mean_fall = 0;
    int falls = 0;
    for (int i = 0; i < 8; ++i) {
      sim.Reset(i / 8.0);
      const Trace tr = Run(sim, 4.0);
      samples += tr.b.size();
      zeros += static_cast<std::size_t>(std::count(tr.b.begin(), tr.b.end(), false));
      if (tr.fell) {
        ++falls;
        mean_fall += tr.t_fall;
      }
    }
    QVERIFY(samples > 0);
    qInfo("walking (position control, 8 start phases): %d of 8 fell, mean %.2f s; b = 0 in %.1f %% of "
          "%zu samples before the falls (DESIGN's target for steady walking: < 10 %%)",
          falls, falls ? mean_fall / falls : 0.0, 100.0 * zeros / samples, samples);
  }
};

QTEST_APPLESS_MAIN(BInformationTest)
#include "b_information_test.moc"
