// The recognizer and corrector commands as a user runs them, on a real process database:
// dataset collect -> recognizer train / evaluate -> corrector train / evaluate, and PSO results
// reused only by the recognizer and compliance objective that made them (a correction scores one
// recognizer's networks under one objective).
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QtTest>

#include "tests/app/cli_process.h"

using exo::test::Cli;
using exo::test::CliResult;
using exo::test::Describe;

namespace {

QJsonObject Json(const CliResult& r) { return QJsonDocument::fromJson(r.out.toUtf8()).object(); }

}  // namespace

class RecognizerPipelineTest : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    db_ = dir_.filePath("process.db");
    // the shipped BDMG in stage 4's world, every step: 12 episodes, 3 000 transitions
    const CliResult r = Cli({"dataset", "collect", "--db", db_, "--sources", "eval", "--eval-policy",
                             QStringLiteral(EXO_MODELS_DIR "/bdmg/bdmg.policy"), "--seed", "1",
                             "--balance", "0,0,0,0,3000", "--compliance", "0,3000"});
    QVERIFY2(r.code == 0, qPrintable(Describe(r)));
    for (const char* seed : {"1", "2"}) {
      const CliResult t = Cli({"recognizer", "train", "--db", db_, "--out", dir_.filePath(QString("rec%1").arg(seed)),
                               "--epochs", "2", "--seed", seed});
      QVERIFY2(t.code == 0, qPrintable(Describe(t)));
    }
  }

  void recognizerEvaluatePrintsTheJsonContract() {
    const CliResult r = Cli({"recognizer", "evaluate", "--db", db_, "--models", dir_.filePath("rec1"), "--json"});
    QVERIFY2(r.code == 0, qPrintable(Describe(r)));
    const QJsonObject j = Json(r);
    for (const char* net : {"balance", "compliance"}) {
      const QJsonObject n = j[net].toObject();
      for (const char* k : {"accuracy", "precision", "recall", "test_samples"}) {
        QVERIFY2(n.contains(k), qPrintable(QString("%1.%2").arg(net, k)));
      }
      QVERIFY(n["test_samples"].toInt() > 0);
      // issue 23: each network against persistence (next label = this label) on the same samples
      const QJsonObject p = n["persistence"].toObject();
      for (const char* k : {"accuracy", "precision", "recall", "test_samples", "confusion"}) {
        QVERIFY2(p.contains(k), qPrintable(QString("%1.persistence.%2").arg(net, k)));
      }
      QCOMPARE(p["test_samples"].toInt(), n["test_samples"].toInt());
      QVERIFY2(n["beats_persistence"].isBool(), net);
      const bool beats = n["accuracy"].toDouble() > p["accuracy"].toDouble() &&
                         n["recall"].toDouble() > p["recall"].toDouble();
      QCOMPARE(n["beats_persistence"].toBool(), beats);
      // and per source: this database holds the evaluation source only
      const QJsonObject by_source = n["by_source"].toObject();
      QCOMPARE(by_source.keys(), QStringList{"evaluation"});
      QCOMPARE(by_source["evaluation"].toObject()["test_samples"].toInt(), n["test_samples"].toInt());
      QVERIFY(by_source["evaluation"].toObject()["beats_persistence"].isBool());
    }
  }

  // --samples all: every sample of a database the networks never saw, not only its held-out part
  void recognizerEvaluateOnAllSamples() {
    const CliResult all = Cli({"recognizer", "evaluate", "--db", db_, "--models", dir_.filePath("rec1"),
                               "--samples", "all", "--json"});
    QVERIFY2(all.code == 0, qPrintable(Describe(all)));
    const CliResult held = Cli({"recognizer", "evaluate", "--db", db_, "--models", dir_.filePath("rec1"), "--json"});
    for (const char* net : {"balance", "compliance"}) {
      QCOMPARE(Json(all)[net].toObject()["test_samples"].toInt(), 3000);
      QCOMPARE(Json(all)[net].toObject()["samples"].toString(), QString("all"));
      QVERIFY(Json(held)[net].toObject()["test_samples"].toInt() < 3000);
    }
    const CliResult bad = Cli({"recognizer", "evaluate", "--db", db_, "--models", dir_.filePath("rec1"),
                               "--samples", "some"});
    QCOMPARE(bad.code, 2);
    QVERIFY2(bad.err.contains("--samples") && bad.err.contains("some"), qPrintable(bad.err));
  }

  void correctionsAreReusedOnlyByTheirRecognizer() {
    const auto train = [&](const char* rec) {
      return Cli({"corrector", "train", "--db", db_, "--recognizer", dir_.filePath(rec), "--out",
                  dir_.filePath(QString("cor-%1").arg(rec)), "--pso-samples", "20", "--epochs", "2", "--seed", "1"});
    };
    const CliResult first = train("rec1");
    QVERIFY2(first.code == 0, qPrintable(Describe(first)));
    QVERIFY2(first.err.contains(", 0 corrected already"), qPrintable(first.err));
    QCOMPARE(Json(first)["samples"].toInt(), 20);
    // the same recognizer again: its 20 PSO results stand, no PSO runs
    const CliResult again = train("rec1");
    QVERIFY2(again.err.contains(", 20 corrected already"), qPrintable(again.err));
    QCOMPARE(Json(again)["samples"].toInt(), 20);
    QVERIFY2(Json(again)["pso_seconds"].toDouble() < 0.1, qPrintable(again.out));
    // another recognizer scores other networks: rec1's results do not count, the PSO runs again
    const CliResult other = train("rec2");
    QVERIFY2(other.err.contains(", 0 corrected already"), qPrintable(other.err));
    QCOMPARE(Json(other)["samples"].toInt(), 20);
    const CliResult eval = Cli({"corrector", "evaluate", "--db", db_, "--recognizer", dir_.filePath("rec2"),
                                "--model", dir_.filePath("cor-rec2/corrector.model"), "--json"});
    QVERIFY2(eval.code == 0, qPrintable(Describe(eval)));
    QVERIFY2(Json(eval)["test_samples"].toInt() > 0, qPrintable(eval.out));
    QCOMPARE(Json(eval)["compliance_objective"].toString(), QString("strap"));
    const QJsonObject strap = Json(eval)["strap_force_at_command_n"].toObject();
    for (const char* k : {"samples", "bdmg", "pso", "corrector", "least_in_omega"}) {
      QVERIFY2(strap.contains(k), k);
    }
  }

  void correctionsAreKeptPerComplianceObjective() {
    // rec1's strap-objective results (previous test) do not count for the network objective
    const CliResult network =
        Cli({"corrector", "train", "--db", db_, "--recognizer", dir_.filePath("rec1"), "--out",
             dir_.filePath("cor-net"), "--pso-samples", "20", "--epochs", "2", "--seed", "1",
             "--compliance-objective", "network"});
    QVERIFY2(network.code == 0, qPrintable(Describe(network)));
    QVERIFY2(network.err.contains(", 0 corrected already"), qPrintable(network.err));
    // evaluate reads the objective from the model and scores with it
    const CliResult eval = Cli({"corrector", "evaluate", "--db", db_, "--recognizer", dir_.filePath("rec1"),
                                "--model", dir_.filePath("cor-net/corrector.model"), "--json"});
    QVERIFY2(eval.code == 0, qPrintable(Describe(eval)));
    QCOMPARE(Json(eval)["compliance_objective"].toString(), QString("network"));
    QCOMPARE(Json(eval)["test_samples"].toInt() > 0, true);
    const CliResult bad = Cli({"corrector", "train", "--db", db_, "--recognizer", dir_.filePath("rec1"),
                               "--compliance-objective", "magic"});
    QCOMPARE(bad.code, 2);
    QVERIFY2(bad.err.contains("--compliance-objective") && bad.err.contains("magic"),
             qPrintable(bad.err));
  }

 private:
  QTemporaryDir dir_{exo::test::ScratchTemplate(QStringLiteral("recognizer-pipeline"))};
  QString db_;
};

QTEST_APPLESS_MAIN(RecognizerPipelineTest)
#include "recognizer_pipeline_test.moc"
