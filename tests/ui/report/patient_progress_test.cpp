// A patient's progress (issue 20 §3) from a real SQLite file: the sessions that ran, by date,
// each with its stored figures (Table 11's 100 % and 40 % shares, DTW per hip and knee, peak
// force, time to below 10 N, distance, speed, falls); planned sessions and other patients' left
// out; the CSV has one row per session; the PDF is written; nothing to show is refused.
#include <QFile>
#include <QGuiApplication>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>

#include "database/database.h"
#include "database/metric_repository.h"
#include "database/patient_repository.h"
#include "database/session_repository.h"
#include "ui/report/patient_progress.h"

using namespace exo;

namespace {

Patient MakePatient(const std::string& code) {
  Patient p;
  p.code = code;
  p.name = "Progress " + code;
  p.birth_year = 1955;
  p.height_m = 1.7;
  p.weight_kg = 70;
  return p;
}

// a session of `patient` that ran and ended with `status`, with the given metrics
int64_t Ran(const Database& db, int64_t patient, const std::string& controller,
            SessionStatus status, const std::vector<MetricValue>& metrics) {
  SessionRepository sessions(db);
  SessionPlan plan;
  plan.patient_id = patient;
  plan.params.controller = controller;
  plan.params.duration_s = 10;
  plan.params.walking_speed_mps = 1;
  const int64_t id = sessions.CreatePlanned(plan, "tester");
  {
    const SessionRunLock lock = sessions.MarkRunning(id, "tester");
    sessions.Finish(id, status, "tester", "test");
  }
  MetricRepository(db).Store(id, metrics);
  return id;
}

std::size_t Index(const std::string& metric) {
  const auto& m = report::progressMeasures();
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (m[i].metric == metric) return i;
  }
  return m.size();
}

}  // namespace

class PatientProgressTest : public QObject {
  Q_OBJECT

 private slots:
  void sessionsByDateWithTheirFigures() {
    QTemporaryDir dir;
    Database db(dir.filePath("progress.db").toStdString());
    PatientRepository patients(db);
    const int64_t p = patients.Add(MakePatient("PG-1"), "tester");
    const int64_t other = patients.Add(MakePatient("PG-2"), "tester");
    const int64_t a = Ran(db, p, "position", SessionStatus::kFell,
                          {{"support_pct_100", 61, "%"}, {"support_pct_40", 12, "%"},
                           {"dtw_right_hip", 3.5, "rad"}, {"peak_force", 290, "N"},
                           {"distance", 0.8, "m"}, {"falls", 1, "count"}});
    const int64_t b = Ran(db, p, "optimal", SessionStatus::kCompleted,
                          {{"support_pct_100", 93, "%"}, {"support_pct_40", 30, "%"},
                           {"dtw_right_hip", 1.2, "rad"}, {"dtw_left_knee", 2.0, "rad"},
                           {"peak_force", 120, "N"}, {"force_response_settle_mean", 0.4, "s"},
                           {"distance", 6.1, "m"}, {"mean_speed", 0.61, "m/s"},
                           {"falls", 0, "count"}});
    Ran(db, other, "optimal", SessionStatus::kCompleted, {{"distance", 9, "m"}});
    SessionPlan planned;
    planned.patient_id = p;
    planned.params.controller = "optimal";
    planned.params.duration_s = 5;
    planned.params.walking_speed_mps = 1;
    SessionRepository(db).CreatePlanned(planned, "tester");  // never ran: no point

    const report::PatientProgress progress = report::loadPatientProgress(db, p);
    QCOMPARE(progress.patient_code, std::string("PG-1"));
    QCOMPARE(progress.points.size(), std::size_t{2});
    QCOMPARE(progress.points[0].session_id, a);
    QCOMPARE(progress.points[1].session_id, b);
    QVERIFY(progress.points[0].date <= progress.points[1].date);
    QCOMPARE(progress.points[0].days, 0.0);
    QVERIFY(progress.points[1].days >= 0 && progress.points[1].days < 1);
    QCOMPARE(progress.points[0].status, std::string("fell"));
    QCOMPARE(progress.controllers, (std::vector<std::string>{"position", "optimal"}));
    QCOMPARE(progress.points[0].values[Index("support_pct_100")], 61.0);
    QCOMPARE(progress.points[1].values[Index("support_pct_40")], 30.0);
    QCOMPARE(progress.points[1].values[Index("force_response_settle_mean")], 0.4);
    QCOMPARE(progress.points[0].values[Index("falls")], 1.0);
    QVERIFY(std::isnan(progress.points[0].values[Index("mean_speed")]));  // not stored: a gap
    for (const char* m : {"dtw_right_hip", "dtw_left_hip", "dtw_right_knee", "dtw_left_knee",
                          "peak_force", "distance", "mean_speed"}) {
      QVERIFY2(Index(m) < report::progressMeasures().size(), m);
    }

    // the plot of a measure: per controller a line and its dots, the points of that controller
    const report::PlotSpec plot = report::progressPlot(progress, Index("distance"));
    QCOMPARE(plot.series.size(), std::size_t{4});
    QCOMPARE(plot.series[1].label, QString("position"));
    QVERIFY(plot.series[1].dots);
    QCOMPARE(plot.series[1].points.size(), std::size_t{1});
    QCOMPARE(plot.series[3].points.front().y(), 6.1);

    const std::string csv = report::progressCsv(progress);
    const QStringList lines = QString::fromStdString(csv).split('\n', Qt::SkipEmptyParts);
    QStringList data;
    for (const QString& l : lines) {
      if (!l.startsWith('#')) data << l;
    }
    QCOMPARE(data.size(), 3);  // header + one row per session
    QVERIFY(data[0].startsWith("session,date,days,controller,status,protocol,support_pct_100,"));
    QVERIFY2(data[1].startsWith(QString::number(a) + ","), qPrintable(data[1]));
    QVERIFY(data[1].contains(",position,fell,"));
    QVERIFY(data[2].contains(",optimal,completed,"));
    QCOMPARE(data[1].count(','), data[0].count(','));

    const QString pdf = dir.filePath("progress.pdf");
    report::writeProgressPdf(progress, pdf);
    QFile f(pdf);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QVERIFY(f.read(4) == "%PDF");
    QVERIFY(f.size() > 5000);
  }

  void nothingToShowIsRefused() {
    QTemporaryDir dir;
    Database db(dir.filePath("empty.db").toStdString());
    const int64_t p = PatientRepository(db).Add(MakePatient("PG-0"), "tester");
    const report::PatientProgress progress = report::loadPatientProgress(db, p);
    QVERIFY(progress.points.empty());
    const QString pdf = dir.filePath("none.pdf");
    QVERIFY_THROWS_EXCEPTION(std::runtime_error, report::writeProgressPdf(progress, pdf));
    QVERIFY(!QFile::exists(pdf));
  }
};

QTEST_MAIN(PatientProgressTest)
#include "patient_progress_test.moc"
