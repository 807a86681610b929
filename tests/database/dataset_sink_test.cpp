// Tests of database/process_database.h: the dataset sink's round trip through a real SQLite
// file (every field, NaN, reopen), runs, corrections, the class-balance summary, and files of
// other applications refused unchanged.

#include <QTemporaryDir>
#include <QtTest>
#include <cmath>
#include <limits>

#include "database/database.h"
#include "database/process_database.h"

namespace exo {
namespace {

// one file per test function (the directory lives as long as the test object)
std::string Path(const QTemporaryDir& dir, const char* name = nullptr) {
  const QString file =
      name ? QString::fromUtf8(name) : QString(QTest::currentTestFunction()) + ".db";
  return dir.filePath(file).toStdString();
}

// sample i with distinct, exactly representable values
ProcessSample MakeSample(int episode, int step) {
  ProcessSample s;
  const double x = episode * 100 + step;
  s.episode = episode;
  s.step = step;
  s.sets = step % 2 == 0 ? (kBalanceSet | kComplianceSet) : kBalanceSet;
  s.time_s = 0.02 * step;
  s.phase = 0.125 * (step % 8);
  s.input.zmp = {0.001 * x, -0.002 * x};
  s.input.support_centre = {0.003 * x, 0.25};
  s.input.xcom = {0.125 + 0.001 * x, -0.0625};
  s.input.xcom_margin = -0.5 + 0.004 * x;
  s.input.hull_points = step % 6;
  for (std::size_t j = 0; j < kJointCount; ++j)
    s.input.q[j] = 0.01 * static_cast<double>(j) + 0.0001 * x;
  s.input.force = {10.5 + x, 0, -3.25};
  s.input.force_leg = static_cast<ForceLeg>(step % 5 - 1);
  s.input.force_f_max = step % 5 >= 3 ? 65 : 300;
  for (std::size_t k = 0; k < 8; ++k)
    s.input.segment_centre[k] = -0.01 * static_cast<double>(k) - 0.001 * x;
  s.input.command = {0.1, -0.2, 0.3 + 0.001 * x, 0.4};
  s.input.nearest = {-0.1, 0.2, 0.5, 0.0625};
  s.input.exo_qd = {1.5 + 0.001 * x, -2.25, 0.125, -0.5};
  s.input.balanced = step % 3 == 0;
  s.balanced_next = step % 4 == 0;
  s.force_next_n = 50.0 + 10 * step;
  s.force_leg_next = static_cast<ForceLeg>(step % 5 - 1);
  s.fallen_next = step == 9;
  return s;
}

void Compare(const ProcessSample& a, const ProcessSample& b) {
  QCOMPARE(a.episode, b.episode);
  QCOMPARE(a.step, b.step);
  QCOMPARE(a.sets, b.sets);
  QCOMPARE(a.time_s, b.time_s);
  QCOMPARE(a.phase, b.phase);
  QCOMPARE(a.input.zmp, b.input.zmp);
  QCOMPARE(a.input.support_centre, b.input.support_centre);
  QCOMPARE(a.input.xcom, b.input.xcom);
  QCOMPARE(a.input.xcom_margin, b.input.xcom_margin);
  QCOMPARE(a.input.hull_points, b.input.hull_points);
  QCOMPARE(a.input.q, b.input.q);
  QCOMPARE(a.input.force, b.input.force);
  QCOMPARE(a.input.force_leg, b.input.force_leg);
  QCOMPARE(a.input.force_f_max, b.input.force_f_max);
  QCOMPARE(a.input.segment_centre, b.input.segment_centre);
  QCOMPARE(a.input.command, b.input.command);
  QCOMPARE(a.input.nearest, b.input.nearest);
  QCOMPARE(a.input.exo_qd, b.input.exo_qd);
  QCOMPARE(a.input.balanced, b.input.balanced);
  QCOMPARE(a.balanced_next, b.balanced_next);
  QCOMPARE(a.force_next_n, b.force_next_n);
  QCOMPARE(a.force_leg_next, b.force_leg_next);
  QCOMPARE(a.fallen_next, b.fallen_next);
}

DatasetRunInfo Run(ProcessSource source) {
  DatasetRunInfo r;
  r.source = source;
  r.policy_path = "runs/curriculum/stage2/policy_latest.policy";
  r.policy_crc32 = 0xDEADBEEF;
  r.stochastic = source != ProcessSource::kEvaluation;
  r.balance_period = 50;
  r.compliance_period = 30;
  r.seed = 0xFEEDFACECAFEBEEFull;  // above 2^63
  r.code_version = "abc123-dirty";
  r.note = "stage 3 policy does not exist yet";
  return r;
}

}  // namespace

class DatasetSinkTest : public QObject {
  Q_OBJECT

 private slots:
  void init() { QVERIFY(dir_.isValid()); }

  void roundTripThroughAFile() {
    std::vector<ProcessSample> written;
    {
      ProcessDatabase db(Path(dir_));
      QCOMPARE(db.schema_version(), 3);
      SqliteDatasetSink sink(db);
      DatasetSink& generic = sink;  // what core/learn sees
      const int64_t run = generic.BeginRun(Run(ProcessSource::kTraining4));
      QVERIFY(run > 0);
      for (int e = 0; e < 3; ++e) {
        std::vector<ProcessSample> batch;
        for (int k = 0; k < 10; ++k) batch.push_back(MakeSample(e, k));
        generic.Write(batch);
        written.insert(written.end(), batch.begin(), batch.end());
      }
      generic.Flush();
      QCOMPARE(sink.written(), int64_t{30});
    }
    ProcessDatabase db(Path(dir_));  // reopened: everything was committed
    const std::vector<StoredTransition> read = db.LoadTransitions();
    QCOMPARE(read.size(), written.size());
    for (std::size_t i = 0; i < read.size(); ++i) {
      Compare(read[i].sample, written[i]);
      QCOMPARE(read[i].source, ProcessSource::kTraining4);
      QCOMPARE(read[i].EpisodeKey(), read[i].run_id * (int64_t{1} << 32) + written[i].episode);
    }
    const auto runs = db.Runs();
    QCOMPARE(runs.size(), std::size_t{1});
    QCOMPARE(runs[0].info.seed, 0xFEEDFACECAFEBEEFull);
    QCOMPARE(runs[0].info.policy_crc32, 0xDEADBEEFu);
    QCOMPARE(runs[0].info.note, std::string("stage 3 policy does not exist yet"));
    QCOMPARE(runs[0].info.balance_period, 50);
    QVERIFY(!runs[0].created_at.empty());
    // the compliance set alone
    QCOMPARE(db.LoadTransitions(kComplianceSet).size(), std::size_t{15});
    QCOMPARE(db.LoadTransitions(kBalanceSet, ProcessSource::kEvaluation).size(), std::size_t{0});
  }

  void nanSurvives() {
    ProcessDatabase db(Path(dir_));
    SqliteDatasetSink sink(db);
    sink.BeginRun(Run(ProcessSource::kEvaluation));
    ProcessSample s = MakeSample(0, 0);
    s.input.zmp[0] = std::numeric_limits<double>::quiet_NaN();
    s.force_next_n = std::numeric_limits<double>::quiet_NaN();
    const std::vector<ProcessSample> one{s};
    sink.Write(one);
    const auto read = db.LoadTransitions();
    QVERIFY(std::isnan(read[0].sample.input.zmp[0]));
    QVERIFY(std::isnan(read[0].sample.force_next_n));
  }

  // rows collected before feature spec v2 have no XCoM (and labels of the ZMP-based b): loading
  // them names the run and what to do, and leaves the file as it was
  void rowsWithoutTheXcomAreRefused() {
    ProcessDatabase db(Path(dir_));
    SqliteDatasetSink sink(db);
    sink.BeginRun(Run(ProcessSource::kTraining3));
    const std::vector<ProcessSample> two{MakeSample(0, 0), MakeSample(0, 1)};
    sink.Write(two);
    db.Exec("UPDATE transitions SET xcom_x = NULL, xcom_y = NULL, xcom_margin = NULL WHERE step = 1");
    try {
      db.LoadTransitions();
      QFAIL("rows without the XCoM were loaded");
    } catch (const DatabaseError& e) {
      const QString what = QString::fromUtf8(e.what());
      QVERIFY2(what.contains("of dataset run 1 has no XCoM") && what.contains("feature spec v2") &&
                   what.contains("collect the dataset again"),
               e.what());
    }
    Statement count = db.Prepare("SELECT count(*) FROM transitions");
    QVERIFY(count.Step());
    QCOMPARE(count.Int64(0), int64_t{2});
  }

  // rows collected before feature spec v3 have no joint velocities: they load as NaN (the
  // balance set and the corrector need none; the compliance data set refuses them)
  void rowsWithoutVelocitiesLoadAsNaN() {
    ProcessDatabase db(Path(dir_));
    SqliteDatasetSink sink(db);
    sink.BeginRun(Run(ProcessSource::kEvaluation));
    const std::vector<ProcessSample> two{MakeSample(0, 0), MakeSample(0, 1)};
    sink.Write(two);
    db.Exec("UPDATE transitions SET qd_right_hip = NULL, qd_left_hip = NULL, qd_right_knee = NULL, "
            "qd_left_knee = NULL WHERE step = 1");
    const std::vector<StoredTransition> read = db.LoadTransitions();
    QCOMPARE(read.size(), std::size_t{2});
    QCOMPARE(read[0].sample.input.exo_qd, two[0].input.exo_qd);
    for (double qd : read[1].sample.input.exo_qd) QVERIFY(std::isnan(qd));
  }

  void writeBeforeBeginRunIsRefused() {
    ProcessDatabase db(Path(dir_));
    SqliteDatasetSink sink(db);
    const std::vector<ProcessSample> one{MakeSample(0, 0)};
    QVERIFY_THROWS_EXCEPTION(std::logic_error, sink.Write(one));
    QCOMPARE(db.LoadTransitions().size(), std::size_t{0});
  }

  void duplicateStepRollsBackTheBatch() {
    ProcessDatabase db(Path(dir_));
    SqliteDatasetSink sink(db);
    sink.BeginRun(Run(ProcessSource::kTraining1));
    const std::vector<ProcessSample> batch{MakeSample(0, 1), MakeSample(0, 2), MakeSample(0, 1)};
    QVERIFY_THROWS_EXCEPTION(DatabaseError, sink.Write(batch));
    QCOMPARE(db.LoadTransitions().size(), std::size_t{0});
  }

  void correctionsRoundTripAndReplace() {
    ProcessDatabase db(Path(dir_));
    SqliteDatasetSink sink(db);
    sink.BeginRun(Run(ProcessSource::kTraining2));
    const std::vector<ProcessSample> batch{MakeSample(1, 0), MakeSample(1, 1)};
    sink.Write(batch);
    const auto rows = db.LoadTransitions();
    CorrectionRecord c;
    c.transition_id = rows[1].id;
    c.z = {0.5, -0.25, 0.125, 1.0};
    c.objective = 0.96;
    c.r_b = 0.93;
    c.r_s = 0.99;
    c.original_objective = 0.4;
    c.iterations = 17;
    c.evaluations = 1800;
    c.terminated = true;
    c.seed = 0x8000000000000001ull;
    c.recognizer = "balance.model 0x1, compliance.model 0x2";
    db.StoreCorrections(std::vector<CorrectionRecord>{c});
    c.objective = 0.97;  // a second run replaces the first
    db.StoreCorrections(std::vector<CorrectionRecord>{c});
    const auto read = db.LoadCorrections();
    QCOMPARE(read.size(), std::size_t{1});
    QCOMPARE(read[0].transition_id, rows[1].id);
    QCOMPARE(read[0].z, c.z);
    QCOMPARE(read[0].objective, 0.97);
    QCOMPARE(read[0].iterations, 17);
    QCOMPARE(read[0].evaluations, int64_t{1800});
    QVERIFY(read[0].terminated);
    QCOMPARE(read[0].seed, c.seed);
    QCOMPARE(read[0].recognizer, c.recognizer);
    // a correction of a missing transition violates the foreign key
    c.transition_id = 999;
    QVERIFY_THROWS_EXCEPTION(DatabaseError, db.StoreCorrections(std::vector<CorrectionRecord>{c}));
  }

  void summaryCountsClasses() {
    ProcessDatabase db(Path(dir_));
    SqliteDatasetSink sink(db);
    sink.BeginRun(Run(ProcessSource::kTraining4));
    std::vector<ProcessSample> batch;
    for (int k = 0; k < 10; ++k) batch.push_back(MakeSample(2, k));
    sink.Write(batch);
    sink.BeginRun(Run(ProcessSource::kEvaluation));
    sink.Write(std::vector<ProcessSample>{MakeSample(0, 0)});
    const auto summary = db.Summary();
    QCOMPARE(summary.size(), std::size_t{2});
    QCOMPARE(summary[0].source, ProcessSource::kEvaluation);
    const ProcessSourceSummary& s = summary[1];
    QCOMPARE(s.source, ProcessSource::kTraining4);
    QCOMPARE(s.samples, int64_t{10});
    QCOMPARE(s.episodes, int64_t{1});
    int64_t balance = 0, imbalance = 0, compliance = 0, overload = 0;
    for (const ProcessSample& p : batch) {
      if (p.sets & kBalanceSet) {
        ++balance;
        imbalance += p.ImbalanceNext() ? 1 : 0;
      }
      if (p.sets & kComplianceSet) {
        ++compliance;
        overload += p.OverloadNext() ? 1 : 0;
      }
    }
    QCOMPARE(s.balance_samples, balance);
    QCOMPARE(s.imbalance_next, imbalance);
    QCOMPARE(s.compliance_samples, compliance);
    QCOMPARE(s.overload_next, overload);
    QVERIFY(overload > 0 && overload < compliance);  // the data exercise both tolerances
  }

  void refusesOtherFiles() {
    // the clinic's database is an ExoBalance file, but not a process database
    const std::string clinic = Path(dir_, "clinic.db");
    { Database db(clinic); }
    const QByteArray before = [&] {
      QFile f(QString::fromStdString(clinic));
      f.open(QIODevice::ReadOnly);
      return f.readAll();
    }();
    try {
      ProcessDatabase db(clinic);
      QFAIL("the clinic database was opened as a process database");
    } catch (const DatabaseError& e) {
      QVERIFY2(QString(e.what()).contains("not an ExoBalance process database"), e.what());
    }
    QFile f(QString::fromStdString(clinic));
    f.open(QIODevice::ReadOnly);
    QCOMPARE(f.readAll(), before);
    // not SQLite at all
    const std::string text = Path(dir_, "notes.txt");
    {
      QFile t(QString::fromStdString(text));
      t.open(QIODevice::WriteOnly);
      t.write(QByteArray(4096, 'x'));
    }
    QVERIFY_THROWS_EXCEPTION(DatabaseError, ProcessDatabase{text});
  }

 private:
  QTemporaryDir dir_;
};

}  // namespace exo

QTEST_APPLESS_MAIN(exo::DatasetSinkTest)
#include "dataset_sink_test.moc"
