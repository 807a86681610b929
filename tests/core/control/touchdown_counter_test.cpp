#include <QtTest>

#include "core/control/touchdown_counter.h"

using namespace exo;

namespace {
// feeds `loaded` at 50 Hz from t0 for `seconds`; returns the time after the last sample
double Feed(TouchdownCounter& c, bool loaded, double t0, double seconds) {
  double t = t0;
  for (; t < t0 + seconds - 1e-9; t += 0.02) c.Update(loaded, t);
  return t;
}
}  // namespace

class TouchdownCounterTest : public QObject {
  Q_OBJECT
 private slots:
  void countsEachStepAfterASwing() {
    TouchdownCounter c;
    double t = Feed(c, true, 0, 0.5);  // standing: no touchdown
    QCOMPARE(c.Count(), 0);
    for (int step = 1; step <= 3; ++step) {
      t = Feed(c, false, t, 0.4);  // swing
      t = Feed(c, true, t, 0.6);   // stance
      QCOMPARE(c.Count(), step);
    }
  }

  void ignoresContactChatterWithinAStance() {
    TouchdownCounter c;
    double t = Feed(c, false, 0, 0.4);
    t = Feed(c, true, t, 0.1);
    QCOMPARE(c.Count(), 1);
    for (int bounce = 0; bounce < 10; ++bounce) {  // the foot rocks: off for one or two ticks
      t = Feed(c, false, t, bounce % 2 ? 0.02 : 0.04);
      t = Feed(c, true, t, 0.04);
    }
    QCOMPARE(c.Count(), 1);
  }

  void resetStartsFromStanding() {
    TouchdownCounter c;
    double t = Feed(c, false, 0, 0.4);
    Feed(c, true, t, 0.1);
    QCOMPARE(c.Count(), 1);
    c.Reset();
    QCOMPARE(c.Count(), 0);
    Feed(c, true, 0, 0.2);  // loaded right after Reset is not a touchdown
    QCOMPARE(c.Count(), 0);
  }
};

QTEST_APPLESS_MAIN(TouchdownCounterTest)
#include "touchdown_counter_test.moc"
