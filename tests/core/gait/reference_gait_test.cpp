#include <QtTest>

#include <algorithm>
#include <cmath>

#include "core/gait/normative_gait.h"
#include "core/gait/reference_gait.h"

using namespace exo;

namespace {
const std::string kClip = std::string(EXO_RESOURCE_DIR) + "/gait/humanoid3d_walk.txt";
const std::string kMot = std::string(EXO_RESOURCE_DIR) + "/gait/opensim_normal_gait.mot";

// the reference's clinical flexion curve of one exo joint sampled at n phases
std::vector<double> Curve(const ReferenceGait& g, ExoJoint j, int n) {
  std::vector<double> out(n);
  std::array<double, kJointCount> q;
  for (int i = 0; i < n; ++i) {
    g.JointAngles(static_cast<double>(i) / n, q.data());
    out[i] = ClinicalFlexion(j, q[kExoJointIndex[static_cast<int>(j)]]);
  }
  return out;
}
double Max(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }
double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
}  // namespace

class ReferenceGaitTest : public QObject {
  Q_OBJECT
 private slots:
  void loadsTheClip() {
    const auto g = ReferenceGait::LoadDeepMimic(kClip);
    QCOMPARE(g.Frames().size(), std::size_t{39});
    QVERIFY(std::abs(g.CycleDuration() - 1.2666) < 1e-3);
    QVERIFY(std::abs(g.StrideLength() - 1.2386) < 1e-3);
    QVERIFY(std::abs(g.Speed() - 0.978) < 0.01);
    // knee values in the clip are -1.36 .. -0.06 about DeepMimic's z: flexion positive here
    double kmin = 10, kmax = -10;
    for (const auto& f : g.Frames()) {
      kmin = std::min(kmin, f.q[19]);
      kmax = std::max(kmax, f.q[19]);
    }
    QVERIFY2(kmin > 0.0 && kmin < 0.15, qPrintable(QString::number(kmin)));
    QVERIFY2(kmax > 1.2 && kmax < 1.45, qPrintable(QString::number(kmax)));
    // the root is z-up: pelvis height about 0.85 m, lateral drift small
    QVERIFY(std::abs(g.Frames()[0].root_pos.z() - 0.8475) < 1e-3);
    QVERIFY(std::abs(g.Frames()[0].root_pos.y()) < 0.1);
  }

  void loopsContinuously() {
    const auto g = ReferenceGait::LoadDeepMimic(kClip);
    const GaitState a = g.At(0.0), b = g.At(1.0 - 1e-9), c = g.At(2.0);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      QVERIFY(std::abs(a.q[j] - b.q[j]) < 1e-6);
      QVERIFY(std::abs(a.q[j] - c.q[j]) < 1e-12);
      QVERIFY(std::abs(a.qd[j] - b.qd[j]) < 1e-3);
    }
  }

  // the clip is a half cycle and its mirror, which do not meet: before CloseMirrorSeam, frame 19
  // had 0.50 rad of second difference at the left shoulder, 0.18 at the left hip, 0.12 at the
  // chest twist, and the pelvis yaw jumped 0.12 rad. Now no frame stands out from the others.
  void hasNoJumpAtTheMirrorSeam() {
    const auto g = ReferenceGait::LoadDeepMimic(kClip);
    const auto& f = g.Frames();
    const int n = static_cast<int>(f.size()) - 1;  // frame n repeats frame 0
    auto at = [&](int i) -> const GaitFrame& { return f[((i % n) + n) % n]; };
    auto yaw = [](const GaitFrame& k) {
      const Eigen::Matrix3d r = k.root_quat.toRotationMatrix();
      return std::atan2(r(1, 0), r(0, 0));
    };
    std::vector<double> bend(n);  // per frame: sum over the joints of |second difference|
    double worst_yaw = 0;
    for (int i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < kJointCount; ++j) bend[i] += std::abs(at(i + 1).q[j] - 2 * at(i).q[j] + at(i - 1).q[j]);
      worst_yaw = std::max(worst_yaw, std::abs(yaw(at(i + 1)) - 2 * yaw(at(i)) + yaw(at(i - 1))));
    }
    std::vector<double> sorted = bend;
    std::sort(sorted.begin(), sorted.end());
    const double worst = sorted.back(), median = sorted[n / 2];
    QVERIFY2(worst < 3 * median, qPrintable(QString("a frame bends %1 rad, the median %2").arg(worst).arg(median)));
    QVERIFY2(worst_yaw < 0.03, qPrintable(QString("pelvis yaw second difference %1 rad").arg(worst_yaw)));
  }

  void velocityIsTheDerivative() {
    const auto g = ReferenceGait::LoadDeepMimic(kClip);
    const double h = 1e-6;
    for (double phase : {0.013, 0.31, 0.5, 0.97}) {
      const GaitState s = g.At(phase), p = g.At(phase + h), m = g.At(phase - h);
      for (std::size_t j = 0; j < kJointCount; ++j) {
        const double fd = (p.q[j] - m.q[j]) / (2 * h * g.CycleDuration());
        QVERIFY2(std::abs(fd - s.qd[j]) < 1e-4 * (1 + std::abs(fd)),
                 qPrintable(QString("joint %1 phase %2: %3 vs %4").arg(j).arg(phase).arg(fd).arg(s.qd[j])));
      }
      const double fdx = (p.root_pos.x() - m.root_pos.x()) / (2 * h * g.CycleDuration());
      QVERIFY(std::abs(fdx - s.root_vel.x()) < 1e-4);
    }
  }

  // SmoothRootRotation passes through the key frames, and its angular velocity is continuous
  // across them; At()'s slerp per interval jumps there by up to 0.8 rad/s
  void smoothRootRotationIsContinuous() {
    const auto g = ReferenceGait::LoadDeepMimic(kClip);
    const int intervals = static_cast<int>(g.Frames().size()) - 1;
    const double h = 1e-6 / intervals;  // phase
    const auto rate = [&g](double from, double to) {  // world angular velocity between two phases
      const Eigen::AngleAxisd turn(g.SmoothRootRotation(to) * g.SmoothRootRotation(from).conjugate());
      return Eigen::Vector3d(turn.axis() * turn.angle() / ((to - from) * g.CycleDuration()));
    };
    double largest_jump = 0, largest_rate = 0, slerp_jump = 0;
    for (int i = 0; i < intervals; ++i) {
      const double knot = static_cast<double>(i) / intervals;
      QVERIFY(g.SmoothRootRotation(knot).angularDistance(g.Frames()[i].root_quat) < 1e-9);
      const Eigen::Vector3d before = rate(knot - 2 * h, knot - h), after = rate(knot + h, knot + 2 * h);
      largest_jump = std::max(largest_jump, (after - before).norm());
      largest_rate = std::max(largest_rate, after.norm());
      slerp_jump = std::max(slerp_jump, (g.At(knot + h).root_angvel - g.At(knot - h).root_angvel).norm());
    }
    QVERIFY2(largest_jump < 0.01 * largest_rate,
             qPrintable(QString("%1 rad/s against %2").arg(largest_jump).arg(largest_rate)));
    QVERIFY2(slerp_jump > 0.1, qPrintable(QString::number(slerp_jump)));  // what this replaces
  }

  void nearestPointFindsTheReference() {
    const auto g = ReferenceGait::LoadDeepMimic(kClip);
    for (double phase : {0.0, 0.25, 0.6025, 0.9}) {
      std::array<double, kJointCount> q;
      g.JointAngles(phase, q.data());
      std::array<double, kExoJointCount> exo;
      for (std::size_t e = 0; e < kExoJointCount; ++e) exo[e] = q[kExoJointIndex[e]];
      const NearestGaitPoint n = g.NearestPoint(exo);
      QVERIFY2(std::abs(n.phase - phase) < 0.003, qPrintable(QString::number(n.phase)));
      QVERIFY(n.distance < 0.02);
      // its velocities are the reference's at its phase
      const GaitState at = g.At(n.phase);
      for (std::size_t e = 0; e < kExoJointCount; ++e) {
        QCOMPARE(n.q[e], at.q[kExoJointIndex[e]]);
        QCOMPARE(n.qd[e], at.qd[kExoJointIndex[e]]);
      }
    }
    // a pose far from the gait is matched to the closest point, never to a farther one
    const NearestGaitPoint far = g.NearestPoint({0.5, 0.5, 1.5, 1.5});
    std::array<double, kJointCount> q;
    for (int i = 0; i < 100; ++i) {
      g.JointAngles(i / 100.0, q.data());
      double d2 = 0;
      const std::array<double, 4> t = {0.5, 0.5, 1.5, 1.5};
      for (std::size_t e = 0; e < kExoJointCount; ++e) d2 += std::pow(q[kExoJointIndex[e]] - t[e], 2);
      QVERIFY(far.distance <= std::sqrt(d2) + 1e-9);
    }
  }

  // Validation against the OpenSim normative table: correlation >= 0.9 after phase alignment;
  // hip flexion and extension peaks and the knee's stance minimum within 10 degrees (0.175 rad);
  // the knee's swing peak within 21 degrees (0.37 rad): the mocap subject flexes the knee to 78
  // degrees in swing, the normative table to 58 (measured 1.368 vs 1.017 rad).
  void matchesNormativeGait_data() {
    QTest::addColumn<int>("joint");
    QTest::newRow("right_hip") << 0;
    QTest::newRow("left_hip") << 1;
    QTest::newRow("right_knee") << 2;
    QTest::newRow("left_knee") << 3;
  }
  void matchesNormativeGait() {
    QFETCH(int, joint);
    const auto g = ReferenceGait::LoadDeepMimic(kClip);
    const auto norm = NormativeGait::LoadMot(kMot);
    const std::vector<double>* ref[] = {&norm.right_hip_flexion, &norm.left_hip_flexion,
                                        &norm.right_knee_flexion, &norm.left_knee_flexion};
    const std::vector<double>& b = *ref[joint];
    const auto a = Curve(g, static_cast<ExoJoint>(joint), static_cast<int>(b.size()));
    int shift = 0;
    const double r = AlignedCorrelation(a, b, &shift);
    qInfo("joint %d: r = %.3f shift %d; max %.3f vs %.3f, min %.3f vs %.3f rad", joint, r, shift,
          Max(a), Max(b), Min(a), Min(b));
    QVERIFY(r >= 0.9);
    const bool knee = joint >= 2;
    QVERIFY(std::abs(Max(a) - Max(b)) <= (knee ? 0.37 : 0.175));
    QVERIFY(std::abs(Min(a) - Min(b)) <= 0.175);
  }

  void rejectsBadFiles() {
    QVERIFY_THROWS_EXCEPTION(std::runtime_error, ReferenceGait::LoadDeepMimic("/nonexistent.txt"));
    QTemporaryFile f;
    QVERIFY(f.open());
    f.write("{\"Frames\": [[1, 2, 3]]}");
    f.close();
    try {
      ReferenceGait::LoadDeepMimic(f.fileName().toStdString());
      QFAIL("no exception");
    } catch (const std::runtime_error& e) {
      QVERIFY(QString(e.what()).contains("frame 0 must hold 44 numbers"));
    }
  }
};

QTEST_APPLESS_MAIN(ReferenceGaitTest)
#include "reference_gait_test.moc"
