// Both front ends store the same record for the same seeded session (issue 20 §2): the CLI's
// `session run` (run as a user does, a process) and the GUI's launcher path (GuiSessionLauncher,
// what the New session screen calls), on one real SQLite file with real MuJoCo. Position
// control under Experiment 1 falls within its three seconds (the wearer model cannot balance
// under it), so both must store 'fell' — never 'completed' — with the same samples, events and
// metrics, and show it as 'fell' in the lists and the trial report. Also: the session service's
// rule from outcome to status, and its parameter mapping.
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>

#include "app/gui/session_launcher.h"
#include "app/wiring/session_service.h"
#include "core/sim/mujoco_handles.h"
#include "database/database.h"
#include "database/metric_repository.h"
#include "database/sample_repository.h"
#include "database/session_repository.h"
#include "tests/app/cli_process.h"
#include "ui/common/session_summary.h"
#include "ui/report/report_csv.h"
#include "ui/report/trial_loader.h"

namespace {

using exo::test::Cli;
using exo::test::Describe;

bool Same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

template <std::size_t N>
bool Same(const std::array<double, N>& a, const std::array<double, N>& b) {
  for (std::size_t i = 0; i < N; ++i) {
    if (!Same(a[i], b[i])) return false;
  }
  return true;
}

// the stored sample columns, every one
bool Same(const exo::Sample& a, const exo::Sample& b) {
  return Same(a.time_s, b.time_s) && Same(a.phase, b.phase) && Same(a.q, b.q) &&
         Same(a.q_ref, b.q_ref) && Same(a.command, b.command) && Same(a.zmp, b.zmp) &&
         Same(a.cop, b.cop) && Same(a.support_centre, b.support_centre) &&
         Same(a.zmp_support_scale, b.zmp_support_scale) &&
         Same(a.cop_support_scale, b.cop_support_scale) && Same(a.zmp_margin_m, b.zmp_margin_m) &&
         Same(a.xcom_margin_m, b.xcom_margin_m) && a.support_points == b.support_points &&
         Same(a.pelvis_x_m, b.pelvis_x_m) && Same(a.pelvis_z_m, b.pelvis_z_m) &&
         Same(a.force, b.force) && Same(a.force_n, b.force_n) && a.force_leg == b.force_leg &&
         a.flags == b.flags;
}

}  // namespace

class SessionServiceTest : public QObject {
  Q_OBJECT

 private:
  QTemporaryDir dir_{exo::test::ScratchTemplate(QStringLiteral("session-service"))};
  QString db_;

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    db_ = dir_.filePath("clinic.db");
    const auto r = Cli({"patient", "add", "--db", db_, "--code", "P-SVC", "--name", "Service Test",
                        "--birth-year", "1960", "--sex", "female", "--height-m", "1.65",
                        "--weight-kg", "62"});
    QVERIFY2(r.code == 0, qPrintable(Describe(r)));
  }

  void outcomeToStatus() {
    using exo::SessionOutcome;
    using exo::SessionStatus;
    using exo::app::StatusForOutcome;
    QCOMPARE(StatusForOutcome(SessionOutcome::kCompleted, 0), SessionStatus::kCompleted);
    QCOMPARE(StatusForOutcome(SessionOutcome::kFallen, 1), SessionStatus::kFell);
    // ran to its end without stopping on falls, but the wearer fell: not completed
    QCOMPARE(StatusForOutcome(SessionOutcome::kCompleted, 2), SessionStatus::kFell);
    QCOMPARE(StatusForOutcome(SessionOutcome::kStopped, 0), SessionStatus::kAborted);
    QCOMPARE(StatusForOutcome(SessionOutcome::kEmergencyStopped, 1), SessionStatus::kAborted);
    QCOMPARE(StatusForOutcome(SessionOutcome::kFault, 0), SessionStatus::kAborted);
  }

  void parametersReachSimulationAndSupervisor() {
    exo::SessionParams p;
    p.friction = 1.1;
    p.body_weight_support_pct = 20;
    p.f_max_hip_n = 250;
    p.f_max_knee_n = 50;
    p.f_min_n = 8;
    p.safety_threshold_n = 150;
    const exo::SimConfig sim = exo::app::SimConfigFor(p, 0.04);
    QCOMPARE(sim.friction, 1.1);
    QCOMPARE(sim.body_weight_support, 0.2);
    QCOMPARE(sim.force.f_max_hip, 250.0);
    QCOMPARE(sim.force.f_max_knee, 50.0);
    QCOMPARE(sim.force.f_min, 8.0);
    QCOMPARE(sim.control_dt, 0.04);
    QCOMPARE(exo::app::SimConfigFor(p).control_dt, exo::SimConfig{}.control_dt);
    const exo::SafetyLimits limits = exo::app::SafetyLimitsFor(p);
    QCOMPARE(limits.force_threshold_n, 150.0);
    // the hold level moves with f_max, keeping the default's margin over it
    QCOMPARE(limits.force_hold_n - 250.0, exo::SafetyLimits{}.force_hold_n - exo::kFMaxHipN);
  }

  void bothFrontEndsStoreTheSameRecord() {
    const QString protocol = QStringLiteral(EXO_RESOURCE_DIR "/protocols/experiment1.json");
    const auto run = Cli({"session", "run", "--db", db_, "--patient", "P-SVC", "--protocol",
                          protocol, "--controller", "position", "--seconds", "3", "--seed", "11",
                          "--notes", "same seed", "--json"});
    QVERIFY2(run.code == 0, qPrintable(Describe(run)));
    const QJsonObject j = QJsonDocument::fromJson(run.out.toUtf8()).object();
    QCOMPARE(j["outcome"].toString(), QString("fallen"));
    QCOMPARE(j["status"].toString(), QString("fell"));
    const int64_t cli_id = j["session_id"].toInteger();

    exo::Database db(db_.toStdString());
    exo::SessionRepository sessions(db);
    const exo::SessionRecord a = sessions.Get(cli_id);
    QCOMPARE(a.status, exo::SessionStatus::kFell);

    // the GUI's path: the launcher the New session screen calls, with the same plan
    auto gait = std::make_shared<const exo::ReferenceGait>(
        exo::ReferenceGait::LoadDeepMimic(exo::DefaultGaitPath()));
    exo::gui::GuiSessionLauncher launcher(db_.toStdString(), gait);
    exo::ui::SessionRequest request;
    request.plan.patient_id = a.patient_id;
    request.plan.protocol_id = a.protocol_id;
    request.plan.params = a.params;
    request.plan.notes = a.notes;
    request.who = a.run_by;
    request.realtime = false;  // a batch trial; the CLI runs batch without --realtime
    const exo::ui::SessionResult r = launcher.start(request)->finish();
    QVERIFY2(r.error.empty(), r.error.c_str());
    QCOMPARE(r.outcome, exo::SessionOutcome::kFallen);
    QCOMPARE(r.status, exo::SessionStatus::kFell);
    const exo::SessionRecord b = sessions.Get(r.session_id);
    QVERIFY(b.id != a.id);

    QCOMPARE(b.status, a.status);
    QCOMPARE(b.patient_id, a.patient_id);
    QCOMPARE(b.protocol_id, a.protocol_id);
    QCOMPARE(b.notes, a.notes);
    QCOMPARE(b.run_by, a.run_by);
    QCOMPARE(b.params.controller, a.params.controller);
    QCOMPARE(b.params.seed, a.params.seed);
    QCOMPARE(b.params.duration_s, a.params.duration_s);
    QCOMPARE(b.params.friction, a.params.friction);
    QCOMPARE(b.params.body_weight_support_pct, a.params.body_weight_support_pct);
    QCOMPARE(b.params.safety_threshold_n, a.params.safety_threshold_n);
    QCOMPARE(b.dropped_samples, a.dropped_samples);

    exo::SampleRepository samples(db);
    const auto sa = samples.ReadSamples(a.id);
    const auto sb = samples.ReadSamples(b.id);
    QVERIFY(sa.size() > 20);
    QCOMPARE(sb.size(), sa.size());
    for (std::size_t i = 0; i < sa.size(); ++i) {
      QVERIFY2(Same(sa[i], sb[i]), qPrintable(QString("sample %1 differs").arg(i)));
    }
    const auto ea = samples.ReadEvents(a.id);
    const auto eb = samples.ReadEvents(b.id);
    QCOMPARE(eb.size(), ea.size());
    bool fall_event = false;
    for (std::size_t i = 0; i < ea.size(); ++i) {
      QCOMPARE(eb[i].type, ea[i].type);
      QCOMPARE(eb[i].code, ea[i].code);
      QVERIFY(Same(eb[i].time_s, ea[i].time_s) && Same(eb[i].value, ea[i].value));
      QCOMPARE(std::string(eb[i].Message()), std::string(ea[i].Message()));
      fall_event |= ea[i].type == exo::EventType::kFall;
    }
    QVERIFY(fall_event);
    const auto ma = exo::MetricRepository(db).Read(a.id);
    const auto mb = exo::MetricRepository(db).Read(b.id);
    QVERIFY(ma.size() > 20);
    QCOMPARE(mb.size(), ma.size());
    for (std::size_t i = 0; i < ma.size(); ++i) {
      QCOMPARE(mb[i].name, ma[i].name);
      QVERIFY2(Same(mb[i].value, ma[i].value), ma[i].name.c_str());
    }

    // shown the same way in the history and review screens' summary and in the trial report
    const exo::ui::SessionSummary summary = exo::ui::loadSessionSummary(db, b.id);
    QCOMPARE(summary.end, exo::ui::SessionEnd::kFallen);
    QCOMPARE(exo::ui::sessionEndText(summary.end), QString("fell"));
    std::vector<exo::report::TrialInput> trials = exo::report::loadTrials(db, {a.id, b.id});
    QCOMPARE(trials[0].status, std::string("fell"));
    QVERIFY(trials[1].fell);
    const std::string csv = exo::report::comparisonCsv(
        exo::report::compareTrials(std::move(trials), exo::MetricsOptions{}), {});
    QVERIFY2(csv.find(std::to_string(a.id) + " (position, fell)") != std::string::npos,
             csv.substr(0, 400).c_str());

    // listed as it was stored, by both
    const auto list = Cli({"session", "list", "--db", db_, "--patient", "P-SVC", "--json"});
    QVERIFY2(list.code == 0, qPrintable(Describe(list)));
    const QJsonArray rows = QJsonDocument::fromJson(list.out.toUtf8()).array();
    QCOMPARE(rows.size(), 2);
    for (const QJsonValue& row : rows) {
      QCOMPARE(row["status"].toString(), QString("fell"));
      QVERIFY(row["fell"].toBool());
    }
  }
};

QTEST_GUILESS_MAIN(SessionServiceTest)
#include "session_service_test.moc"
