// The shipped human-exoskeleton MJCF (resources/model/exo_human.xml) against paper Tables 8/9,
// §5.2's sensors and segment centres, and the drive limits ExoSimulation enforces.
#include <QtTest>

#include <cmath>
#include <string>

#include "core/gait/joints.h"
#include "core/sim/exo_simulation.h"
#include "core/sim/mujoco_handles.h"
#include "tests/core/sim/sim_test_support.h"

using namespace exo;

namespace {

// Table 8, "human + exoskeleton" kg; bilateral parts count twice
struct Part {
  const char* name;
  double kg;
  int count;
};
constexpr Part kTable8[] = {
    {"head", 3.3, 1},           {"neck", 2.475, 1},         {"shoulder", 1.5, 2},
    {"chest", 10.25, 1},        {"abdomen", 12.25, 1},      {"pelvis", 10.425 + 1, 1},
    {"upper arm", 1.8, 2},      {"forearm", 1.0125, 2},     {"hand", 0.5625, 2},
    {"thigh", 7.125 + 1.5, 2},  {"lower leg", 3.5625 + 1.5, 2}, {"hip joint", 0.375 + 2.5, 2},
    {"knee joint", 0.375 + 3, 2}, {"ankle joint", 0.1875 + 0.5, 2}, {"foot", 1.275 + 1, 2}};
constexpr double kTable8StatedTotal = 75 + 21;

double Table8Sum() {
  double sum = 0;
  for (const Part& p : kTable8) sum += p.kg * p.count;
  return sum;
}

int Id(const mjModel* m, mjtObj type, const std::string& name) { return mj_name2id(m, type, name.c_str()); }

}  // namespace

class ModelTest : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    model_ = LoadModel(DefaultModelPath());
    QVERIFY(model_);
  }

  void totalMassFollowsTable8() {
    const double total = mj_getTotalmass(model_.get());
    const double sum = Table8Sum();
    QVERIFY2(std::abs(sum - 95.25) < 1e-9, qPrintable(QString::number(sum)));
    QVERIFY2(std::abs(total - sum) / sum < 0.01, qPrintable(QString("model %1 kg, Table 8 rows %2 kg").arg(total).arg(sum)));
    QVERIFY(std::abs(total - 95.25) < 1e-6);
    // the table's stated total (75 + 21 kg) exceeds the sum of its rows: 95.25 / 96 = 0.992
    QVERIFY2(std::abs(total - kTable8StatedTotal) / kTable8StatedTotal < 0.01,
             qPrintable(QString("%1 vs stated %2").arg(total).arg(kTable8StatedTotal)));
  }

  void bodyMassesFollowTable8() {
    const struct {
      const char* body;
      double kg;
    } expected[] = {
        {"pelvis", 10.425 + 1 + 12.25},             // pelvis + exo frame + abdomen
        {"chest", 10.25 + 2 * 1.5},                 // chest + both shoulders
        {"head", 2.475 + 3.3},                      // neck + head
        {"right_upper_arm", 1.8},      {"left_forearm", 1.0125},     {"right_hand", 0.5625},
        {"right_thigh", 7.125 + 1.5 + 0.375 + 2.5},  // thigh + hip joint incl. the motor
        {"left_thigh", 7.125 + 1.5 + 0.375 + 2.5},
        {"right_shank", 3.5625 + 1.5 + 0.375 + 3},  // lower leg + knee joint incl. the motor
        {"left_shank", 3.5625 + 1.5 + 0.375 + 3},
        {"right_foot", 1.275 + 1 + 0.1875 + 0.5},   // foot + ankle joint
        {"left_foot", 1.275 + 1 + 0.1875 + 0.5},
    };
    for (const auto& e : expected) {
      const int b = Id(model_.get(), mjOBJ_BODY, e.body);
      QVERIFY2(b > 0, e.body);
      QVERIFY2(std::abs(model_->body_mass[b] - e.kg) < 1e-9,
               qPrintable(QString("%1: %2 kg, expected %3").arg(e.body).arg(model_->body_mass[b]).arg(e.kg)));
    }
  }

  void thirtyJointsInQposOrder() {
    const mjModel* m = model_.get();
    QCOMPARE(m->njnt, 31);  // root + Table 9's 30 DoF
    QCOMPARE(m->nq, 7 + 30);
    QCOMPARE(m->nv, 6 + 30);
    QCOMPARE(m->jnt_type[0], static_cast<int>(mjJNT_FREE));
    for (std::size_t i = 0; i < kJointCount; ++i) {
      const std::string name(kJointNames[i]);
      const int j = Id(m, mjOBJ_JOINT, name);
      QVERIFY2(j > 0, name.c_str());
      QCOMPARE(m->jnt_type[j], static_cast<int>(mjJNT_HINGE));
      QCOMPARE(m->jnt_qposadr[j], 7 + static_cast<int>(i));
      QCOMPARE(m->jnt_dofadr[j], 6 + static_cast<int>(i));
      QVERIFY2(m->jnt_limited[j], name.c_str());
      QVERIFY2(m->jnt_range[2 * j] <= 0 && m->jnt_range[2 * j + 1] >= 0, name.c_str());  // neutral pose allowed
      // every joint has a torque motor of the same name on it (ExoSimulation's PD servos)
      const int a = Id(m, mjOBJ_ACTUATOR, name);
      QVERIFY2(a >= 0, name.c_str());
      QCOMPARE(m->actuator_trntype[a], static_cast<int>(mjTRN_JOINT));
      QCOMPARE(m->actuator_trnid[2 * a], j);
      QVERIFY(m->actuator_ctrllimited[a]);
    }
    QCOMPARE(m->nu, 30);
  }

  void exoDrivesHave150NmActuators() {
    const mjModel* m = model_.get();
    for (std::size_t e : kExoJointIndex) {
      const std::string name(kJointNames[e]);
      QVERIFY2(name.ends_with("hip_y") || name.ends_with("knee_y"), name.c_str());
      const int a = Id(m, mjOBJ_ACTUATOR, name);
      // headroom for the damping that core/sim adds back (exo_simulation.cpp ComputeTorques)
      QVERIFY(m->actuator_ctrlrange[2 * a + 1] >= 150.0 + m->dof_damping[m->jnt_dofadr[Id(m, mjOBJ_JOINT, name)]] * 9.5);
      QCOMPARE(m->actuator_gear[6 * a], 1.0);  // ctrl is the joint torque in N m
    }
    QCOMPARE(ExoDriveLimits{}.peak_torque_nm, 150.0);
  }

  void simulationClampsExoTorqueToThePeak_data() {
    QTest::addColumn<double>("peak");
    QTest::newRow("default 150 N m") << 150.0;
    QTest::newRow("configured 80 N m (below the MJCF's ctrlrange)") << 80.0;
  }
  void simulationClampsExoTorqueToThePeak() {
    QFETCH(double, peak);
    SimConfig c;
    c.drive.peak_torque_nm = peak;
    ExoSimulation sim(c, test::StandingGait());
    JointTargets t = test::ZeroTargets();
    // knees driven far into their extension stop (-0.05 rad): kp * error is ~2000 N m, the
    // joint sits still on the limit, so the drive delivers its full peak torque
    const std::size_t rk = kExoJointIndex[static_cast<int>(ExoJoint::kRightKnee)];
    const std::size_t lk = kExoJointIndex[static_cast<int>(ExoJoint::kLeftKnee)];
    t.q[rk] = t.q[lk] = -2.0;
    // a wearer joint far from its target is limited by its own ctrlrange (hip_x: 300 N m)
    const std::size_t rhx = 16;
    QCOMPARE(kJointNames[rhx], std::string_view("right_hip_x"));
    t.q[rhx] = 0.6;
    for (int i = 0; i < 10; ++i) sim.Step(t);
    const mjModel* m = sim.Model();
    const mjData* d = sim.Data();
    for (std::size_t j : {rk, lk}) {
      const double net = sim.DriveTorque(j);
      QVERIFY2(net >= -peak - 1e-9 && net < -0.98 * peak,
               qPrintable(QString("%1: %2 N m, peak %3").arg(kJointNames[j].data()).arg(net).arg(peak)));
    }
    const double hip_x = d->ctrl[Id(m, mjOBJ_ACTUATOR, "right_hip_x")];
    QVERIFY2(std::abs(hip_x) <= 300 + 1e-9 && std::abs(hip_x) > 100, qPrintable(QString::number(hip_x)));
  }

  void sensorsOfSection52() {
    const mjModel* m = model_.get();
    const auto expect = [&](const char* name, mjtSensor type, mjtObj objtype, const char* obj, int dim) {
      const int s = Id(m, mjOBJ_SENSOR, name);
      QVERIFY2(s >= 0, name);
      QVERIFY2(m->sensor_type[s] == type, name);
      QVERIFY2(m->sensor_objtype[s] == objtype, name);
      QVERIFY2(m->sensor_objid[s] == Id(m, objtype, obj), name);
      QVERIFY2(m->sensor_dim[s] == dim, name);
    };
    expect("pelvis_pos", mjSENS_FRAMEPOS, mjOBJ_SITE, "pelvis_imu", 3);
    expect("pelvis_vel", mjSENS_VELOCIMETER, mjOBJ_SITE, "pelvis_imu", 3);
    expect("pelvis_gyro", mjSENS_GYRO, mjOBJ_SITE, "pelvis_imu", 3);
    QCOMPARE(m->site_bodyid[Id(m, mjOBJ_SITE, "pelvis_imu")], Id(m, mjOBJ_BODY, "pelvis"));
    for (const char* side : {"right", "left"}) {
      for (const char* joint : {"hip_y", "knee_y"}) {
        const std::string j = std::string(side) + "_" + joint;
        expect((j + "_pos").c_str(), mjSENS_JOINTPOS, mjOBJ_JOINT, j.c_str(), 1);
      }
      const int foot = Id(m, mjOBJ_BODY, std::string(side) + "_foot");
      const double medial_sign = std::string(side) == "right" ? 1 : -1;  // towards the midline
      for (const char* end : {"heel", "toe"}) {
        for (const char* edge : {"medial", "lateral"}) {
          const std::string name = std::string(side) + "_" + end + "_" + edge;
          expect(name.c_str(), mjSENS_TOUCH, mjOBJ_SITE, name.c_str(), 1);
          const int site = Id(m, mjOBJ_SITE, name);
          QCOMPARE(m->site_bodyid[site], foot);
          const double* p = m->site_pos + 3 * site;
          QVERIFY2((std::string(end) == "heel") == (p[0] < 0), name.c_str());
          QVERIFY2((std::string(edge) == "medial") == (medial_sign * p[1] > 0), name.c_str());
          QVERIFY2(std::abs(p[2] + 0.05) < 1e-9, name.c_str());  // on the sole
        }
      }
    }
  }

  void touchSensorsCarryTheBodyWeightWhenStanding_data() {
    QTest::addColumn<double>("friction");
    QTest::addColumn<bool>("every_cell");  // all eight cells loaded, not only the sum
    QTest::newRow("friction 1.0") << 1.0 << true;
    // on the default (stages 3-4) ground the PD-held stance settles with one toe corner unloaded
    QTest::newRow("friction 1.7") << 1.7 << false;
  }
  void touchSensorsCarryTheBodyWeightWhenStanding() {
    QFETCH(double, friction);
    QFETCH(bool, every_cell);
    SimConfig config;
    config.friction = friction;
    ExoSimulation sim(config, test::StandingGait());
    for (int i = 0; i < 50; ++i) QCOMPARE(sim.Step(test::ZeroTargets()), TickStatus::kOk);
    const mjModel* m = sim.Model();
    const mjData* d = sim.Data();
    double sum = 0;
    for (const char* side : {"right", "left"}) {
      for (const char* cell : {"heel_medial", "heel_lateral", "toe_medial", "toe_lateral"}) {
        const std::string name = std::string(side) + "_" + cell;
        const double f = d->sensordata[m->sensor_adr[Id(m, mjOBJ_SENSOR, name)]];
        QVERIFY2(!every_cell || f > 20, qPrintable(QString("%1 reads %2 N").arg(name.c_str()).arg(f)));
        QVERIFY2(f >= 0, qPrintable(QString("%1 reads %2 N").arg(name.c_str()).arg(f)));
        sum += f;
      }
    }
    const double weight = sim.TotalMass() * -m->opt.gravity[2];
    QVERIFY2(std::abs(sum - weight) / weight < 0.03, qPrintable(QString("%1 N vs %2 N").arg(sum).arg(weight)));
  }

  void segmentCentreSites_data() {
    QTest::addColumn<QString>("site");
    QTest::addColumn<QString>("joint");
    QTest::addColumn<double>("distance");
    QTest::newRow("right thigh") << "right_thigh_centre" << "right_hip_y" << 0.24;
    QTest::newRow("left thigh") << "left_thigh_centre" << "left_hip_y" << 0.24;
    QTest::newRow("right shank") << "right_shank_centre" << "right_knee_y" << 0.19;
    QTest::newRow("left shank") << "left_shank_centre" << "left_knee_y" << 0.19;
  }
  void segmentCentreSites() {
    QFETCH(QString, site);
    QFETCH(QString, joint);
    QFETCH(double, distance);
    const mjModel* m = model_.get();
    MjDataPtr d = MakeData(m);
    const int s = Id(m, mjOBJ_SITE, site.toStdString());
    const int j = Id(m, mjOBJ_JOINT, joint.toStdString());
    QVERIFY(s >= 0 && j >= 0);
    // standing pose (qpos0): the centre hangs straight below the joint
    mj_kinematics(m, d.get());
    Eigen::Vector3d delta = Eigen::Vector3d(d->site_xpos + 3 * s) - Eigen::Vector3d(d->xanchor + 3 * j);
    QVERIFY2(std::abs(delta.norm() - distance) < 1e-9, qPrintable(QString::number(delta.norm())));
    QVERIFY(delta.head<2>().norm() < 1e-9 && delta.z() < 0);
    // a rigid link: the distance holds in a flexed pose too
    d->qpos[m->jnt_qposadr[j]] = std::string(joint.toStdString()).ends_with("hip_y") ? -0.7 : 1.1;
    mj_kinematics(m, d.get());
    delta = Eigen::Vector3d(d->site_xpos + 3 * s) - Eigen::Vector3d(d->xanchor + 3 * j);
    QVERIFY2(std::abs(delta.norm() - distance) < 1e-9, qPrintable(QString::number(delta.norm())));
    QVERIFY(delta.head<2>().norm() > 0.1);
    // framepos sensors of the centres report the same point
    const int sensor = Id(m, mjOBJ_SENSOR, site.toStdString() + "_pos");
    QVERIFY(sensor >= 0);
    QCOMPARE(m->sensor_objid[sensor], s);
  }

  void standingPosesPutTheSolesFlatOnTheFloor_data() {
    QTest::addColumn<double>("lean");
    QTest::newRow("neutral") << 0.0;
    QTest::newRow("quiet stance") << test::kQuietStanceLean;
  }
  void standingPosesPutTheSolesFlatOnTheFloor() {
    // the test helper's standing "gait": every sole cell at z = 0
    QFETCH(double, lean);
    QCOMPARE(kJointNames[test::kRightHipY], std::string_view("right_hip_y"));
    QCOMPARE(kJointNames[test::kLeftHipY], std::string_view("left_hip_y"));
    QCOMPARE(kJointNames[test::kRightAnkleY], std::string_view("right_ankle_y"));
    QCOMPARE(kJointNames[test::kLeftAnkleY], std::string_view("left_ankle_y"));
    const mjModel* m = model_.get();
    MjDataPtr d = MakeData(m);
    const GaitState pose = test::StandingGait(lean)->At(0.37);
    d->qpos[2] = pose.root_pos.z();
    for (std::size_t i = 0; i < kJointCount; ++i) d->qpos[7 + i] = pose.q[i];
    mj_kinematics(m, d.get());
    for (const char* side : {"right", "left"}) {
      for (const char* cell : {"heel_medial", "heel_lateral", "toe_medial", "toe_lateral"}) {
        const std::string name = std::string(side) + "_" + cell;
        const double z = d->site_xpos[3 * Id(m, mjOBJ_SITE, name) + 2];
        QVERIFY2(std::abs(z) < 1e-9, qPrintable(QString("%1 at z = %2").arg(name.c_str()).arg(z)));
      }
    }
    // quiet stance: the CoM is over the middle of the feet, the neutral pose's is near the heels
    mj_comPos(m, d.get());
    const double com_x = d->subtree_com[3 * 1];
    const double heel = d->site_xpos[3 * Id(m, mjOBJ_SITE, "right_heel_medial")];
    const double toe = d->site_xpos[3 * Id(m, mjOBJ_SITE, "right_toe_medial")];
    const double along = (com_x - heel) / (toe - heel);  // 0 at the heel cells, 1 at the toes
    QVERIFY2(lean > 0 ? (along > 0.3 && along < 0.7) : along < 0.3, qPrintable(QString::number(along)));
  }

 private:
  MjModelPtr model_;
};

QTEST_APPLESS_MAIN(ModelTest)
#include "model_test.moc"
