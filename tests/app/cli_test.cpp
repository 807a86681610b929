// exobalance-cli simulate and exobalance-lab evaluate, train, reference-dynamics as a user runs
// them (QProcess): usage errors exit 2 and name what is wrong, each program refuses the other's
// commands, a valid run prints the JSON contract (app/cli/json_output.h), --frames writes PNGs.
#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include "tests/app/cli_process.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

using Result = exo::test::CliResult;
using exo::test::Cli;
using exo::test::Describe;
using exo::test::Lab;

// the research commands are exobalance-lab's (issue 21 §1)
bool IsLabCommand(const QStringList& args) {
  return !args.isEmpty() && (args[0] == "evaluate" || args[0] == "train" ||
                             args[0] == "reference-dynamics");
}

QString ScratchTemplate() { return exo::test::ScratchTemplate(QStringLiteral("cli-test")); }

QString WriteFile(const QTemporaryDir& dir, const QString& name, const QByteArray& text) {
  const QString path = dir.filePath(name);
  QFile f(path);
  if (f.open(QIODevice::WriteOnly)) f.write(text);
  return path;
}

bool IsNumber(const QJsonValue& v) { return v.isDouble() && std::isfinite(v.toDouble()); }

}  // namespace

class CliTest : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QVERIFY2(QFile::exists(QStringLiteral(EXO_CLI)), EXO_CLI);
    QVERIFY(tmp_.isValid());
  }

  void usageErrorsExitTwo_data() {
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QStringList>("mentions");
    const QString bad_protocol =
        WriteFile(tmp_, "bad_protocol.json",
                  R"({"name": "p", "events": [{"trigger": {"type": "time", "at_s": 1}, "segment": "right_thigh",
                      "magnitude_n": 5000}]})");
    const QString broken_json = WriteFile(tmp_, "broken.json", R"({"name": "p", "events": [)");
    QTest::newRow("unknown controller") << QStringList{"simulate", "--controller", "telepathy", "--seconds", "1"}
                                        << QStringList{"telepathy", "position"};
    QTest::newRow("missing protocol file") << QStringList{"simulate", "--protocol", "/nonexistent/p.json"}
                                           << QStringList{"/nonexistent/p.json"};
    QTest::newRow("invalid protocol") << QStringList{"simulate", "--protocol", bad_protocol, "--seconds", "1"}
                                      << QStringList{"magnitude_n", "event 0", bad_protocol};
    QTest::newRow("protocol not JSON") << QStringList{"simulate", "--protocol", broken_json}
                                       << QStringList{broken_json, "JSON"};
    QTest::newRow("evaluate: invalid protocol")
        << QStringList{"evaluate", "--controller", "position", "--protocol", bad_protocol}
        << QStringList{"magnitude_n", bad_protocol};
    QTest::newRow("seconds 0") << QStringList{"simulate", "--seconds", "0"} << QStringList{"--seconds", "0"};
    QTest::newRow("seconds too long") << QStringList{"simulate", "--seconds", "1e9"} << QStringList{"--seconds"};
    QTest::newRow("seconds not a number") << QStringList{"simulate", "--seconds", "abc"} << QStringList{"--seconds", "abc"};
    QTest::newRow("friction too high") << QStringList{"simulate", "--friction", "9"} << QStringList{"--friction", "9"};
    QTest::newRow("friction too low") << QStringList{"simulate", "--friction", "0.01"} << QStringList{"--friction"};
    QTest::newRow("unknown option") << QStringList{"simulate", "--speed", "3"} << QStringList{"--speed"};
    QTest::newRow("option without value") << QStringList{"simulate", "--seconds"} << QStringList{"--seconds"};
    QTest::newRow("compliance check too late")
        << QStringList{"evaluate", "--controller", "position", "--compliance-at", "9"}
        << QStringList{"--compliance-at", "9"};
    QTest::newRow("no compliance phases")
        << QStringList{"evaluate", "--controller", "position", "--compliance-phases", "0"}
        << QStringList{"--compliance-phases", "0"};
    QTest::newRow("assist above 1") << QStringList{"evaluate", "--controller", "position", "--assist", "2"}
                                    << QStringList{"--assist", "2"};
    QTest::newRow("evaluate: bws above 0.5")
        << QStringList{"evaluate", "--controller", "position", "--bws", "0.6"}
        << QStringList{"--bws", "0.6"};
    QTest::newRow("unknown joint group")
        << QStringList{"reference-dynamics", "--hold", "arms,legs"} << QStringList{"--hold", "legs"};
    QTest::newRow("missing clip") << QStringList{"reference-dynamics", "--clip", "/nonexistent/clip.txt"}
                                  << QStringList{"/nonexistent/clip.txt"};
    QTest::newRow("invalid clip") << QStringList{"reference-dynamics", "--clip", broken_json}
                                  << QStringList{broken_json};
    QTest::newRow("an experiment's option that was removed (issue 21 §2)")
        << QStringList{"train", "--stage", "4", "--balance-shaping", "1"}
        << QStringList{"unknown option '--balance-shaping'", "usage: exobalance-lab train"};
    QTest::newRow("friction-low below the range")
        << QStringList{"train", "--stage", "4", "--friction-low", "0.01"} << QStringList{"--friction-low"};
    QTest::newRow("yield shaping below 1 N")
        << QStringList{"train", "--stage", "4", "--yield-shaping", "0.5"} << QStringList{"--yield-shaping"};
    QTest::newRow("negative speed limit")
        << QStringList{"train", "--stage", "4", "--speed-limit", "-1"} << QStringList{"--speed-limit"};
    QTest::newRow("unknown command") << QStringList{"fly"} << QStringList{"fly"};
    QTest::newRow("a lab command in the clinic's program")
        << QStringList{"dataset", "summary", "--db", "x.db"} << QStringList{"exobalance-lab dataset"};
    QTest::newRow("no command") << QStringList{} << QStringList{"usage"};
  }
  void usageErrorsExitTwo() {
    QFETCH(QStringList, args);
    QFETCH(QStringList, mentions);
    const Result r = IsLabCommand(args) ? Lab(args) : Cli(args);
    QVERIFY2(r.code == 2, qPrintable(Describe(r)));
    QVERIFY2(r.out.trimmed().isEmpty(), qPrintable(Describe(r)));  // errors go to stderr
    for (const QString& m : mentions) {
      QVERIFY2(r.err.contains(m), qPrintable(QString("stderr does not name '%1'\n%2").arg(m, Describe(r))));
    }
  }

  void theLabRefusesTheClinicsCommands() {
    const Result r = Lab({"export", "--session", "1"});
    QVERIFY2(r.code == 2, qPrintable(Describe(r)));
    QVERIFY2(r.err.contains("exobalance-cli export"), qPrintable(Describe(r)));
    const Result help = Lab({"help"});
    QCOMPARE(help.code, 0);
    QVERIFY2(help.out.contains("  train --stage N") && !help.out.contains("  export "), qPrintable(help.out));
  }

  void simulatePrintsTheJsonContract() {
    const Result r = Cli({"simulate", "--controller", "position", "--seconds", "1", "--json"});
    QVERIFY2(r.code == 0, qPrintable(Describe(r)));
    QJsonParseError error;
    const QJsonDocument doc = QJsonDocument::fromJson(r.out.toUtf8(), &error);
    QVERIFY2(error.error == QJsonParseError::NoError && doc.isObject(), qPrintable(error.errorString() + "\n" + r.out));
    const QJsonObject j = doc.object();
    for (const char* key : {"seconds_simulated", "distance_m", "fell", "gait_cycles", "zmp_support_pct",
                            "cart_table_zmp_support_pct", "tracking_error_rad",
                            "peak_interaction_force_n", "realtime_factor"}) {
      QVERIFY2(j.contains(key), key);
    }
    const double seconds = j["seconds_simulated"].toDouble();
    QVERIFY(IsNumber(j["seconds_simulated"]) && seconds > 0 && seconds <= 1.0 + 1e-9);
    QVERIFY(j["fell"].isBool());
    // the session stops at a fall; otherwise it runs the whole second
    if (!j["fell"].toBool()) QVERIFY(std::abs(seconds - 1.0) < 0.021);
    QVERIFY(IsNumber(j["distance_m"]));
    QVERIFY(IsNumber(j["gait_cycles"]) && j["gait_cycles"].toDouble() >= 0 &&
            j["gait_cycles"].toDouble() == std::floor(j["gait_cycles"].toDouble()));
    QVERIFY(IsNumber(j["peak_interaction_force_n"]) && j["peak_interaction_force_n"].toDouble() == 0);  // no protocol
    QVERIFY(IsNumber(j["realtime_factor"]) && j["realtime_factor"].toDouble() > 0);
    // Table 11's support domains (foot pressure) and the cart-table ZMP's: nested, so the
    // shares never decrease with k
    for (const char* key : {"zmp_support_pct", "cart_table_zmp_support_pct"}) {
      const QJsonObject pct = j[key].toObject();
      QCOMPARE(pct.size(), 5);
      double previous = 0;
      for (const char* k : {"20", "40", "60", "80", "100"}) {
        QVERIFY2(IsNumber(pct[k]), qPrintable(QString("%1 %2").arg(key, k)));
        const double v = pct[k].toDouble();
        QVERIFY2(v >= previous - 1e-9 && v <= 100, qPrintable(QString("%1 %2: %3").arg(key, k).arg(v)));
        previous = v;
      }
    }
    // Table 11 is the CoP of the sole pressure: in the first second of walking it stays in the
    // loaded soles (the cart-table ZMP of this walk lies in its polygon in a few % of samples)
    if (!j["fell"].toBool()) {
      QVERIFY2(j["zmp_support_pct"].toObject()["100"].toDouble() >= 80, qPrintable(r.out));
    }
    const QJsonObject err = j["tracking_error_rad"].toObject();
    QCOMPARE(err.size(), 4);
    for (const char* k : {"right_hip", "left_hip", "right_knee", "left_knee"}) {
      QVERIFY2(IsNumber(err[k]) && err[k].toDouble() >= 0 && err[k].toDouble() < 3, k);
    }
    // the same seed and options give the same session
    const Result again = Cli({"simulate", "--controller", "position", "--seconds", "1", "--json"});
    QVERIFY2(again.code == 0, qPrintable(Describe(again)));
    QJsonObject a = QJsonDocument::fromJson(again.out.toUtf8()).object(), b = j;
    a.remove("realtime_factor");
    b.remove("realtime_factor");
    QCOMPARE(a, b);
  }

  void protocolForcesReachTheSession() {
    const QString protocol = WriteFile(tmp_, "strap.json", R"({"name": "strap", "events": [
        {"trigger": {"type": "time", "at_s": 0.1}, "segment": "right_thigh", "kind": "interaction",
         "magnitude_n": 60, "direction": [0, 0, -1]}]})");
    const Result r = Cli({"simulate", "--controller", "position", "--seconds", "0.5", "--protocol", protocol, "--json"});
    QVERIFY2(r.code == 0, qPrintable(Describe(r)));
    const QJsonObject j = QJsonDocument::fromJson(r.out.toUtf8()).object();
    const double peak = j["peak_interaction_force_n"].toDouble();
    // the strap (§5.2) is a 4000 N/m spring towards its aim point on the thigh's arc: it starts
    // at 60 N and grows while position control carries the leg on, at most k x 2r = 1920 N
    QVERIFY2(peak > 20 && peak < 4000 * 2 * 0.24, qPrintable(QString::number(peak)));
  }

  // evaluate under a protocol: every episode is perturbed, and the peaks are summarised
  void evaluateUnderAProtocolSummarisesThePeakForces() {
    const QString protocol = QString(EXO_RESOURCE_DIR) + "/protocols/experiment1.json";
    const Result r = Lab({"evaluate", "--controller", "position", "--episodes", "3", "--seconds", "1.5",
                          "--seed", "3", "--protocol", protocol, "--compliance-phases", "1", "--json"});
    QVERIFY2(r.code == 0, qPrintable(Describe(r)));
    const QJsonObject j = QJsonDocument::fromJson(r.out.toUtf8()).object();
    const QJsonObject p = j["protocol"].toObject();
    QCOMPARE(p["name"].toString(), QStringLiteral("Experiment 1"));
    std::vector<double> peaks;
    for (const QJsonValue& e : j["per_episode"].toArray()) peaks.push_back(e.toObject()["peak_force_n"].toDouble());
    QCOMPARE(peaks.size(), std::size_t{3});
    std::sort(peaks.begin(), peaks.end());
    const QJsonObject f = p["peak_force_n"].toObject();
    QCOMPARE(f["max"].toDouble(), peaks[2]);
    QCOMPARE(f["median"].toDouble(), peaks[1]);
    QVERIFY2(peaks[2] > 20, "no episode felt the 60 N of Experiment 1");
    QCOMPARE(p["episodes_above_safety_threshold"].toInt(),
             static_cast<int>(std::count_if(peaks.begin(), peaks.end(), [](double x) { return x > 180; })));
    // without --protocol there is no protocol section
    const Result plain = Lab({"evaluate", "--controller", "position", "--episodes", "1", "--seconds", "0.5",
                              "--compliance-phases", "1", "--json"});
    QVERIFY2(plain.code == 0, qPrintable(Describe(plain)));
    QVERIFY(!QJsonDocument::fromJson(plain.out.toUtf8()).object().contains("protocol"));
  }

  // evaluate's JSON contract (issue 3 §5), and the compliance check at the instant asked for
  void evaluatePrintsTheJsonContract() {
    const Result r = Lab({"evaluate", "--controller", "position", "--episodes", "2", "--seconds", "2",
                          "--seed", "3", "--compliance-at", "0.4", "--json"});
    QVERIFY2(r.code == 0, qPrintable(Describe(r)));
    const QJsonObject j = QJsonDocument::fromJson(r.out.toUtf8()).object();
    QCOMPARE(j["episodes"].toInt(), 2);
    for (const char* k : {"fall_rate", "mean_distance_m", "mean_speed_mps", "gait_cycles_mean"}) {
      QVERIFY2(IsNumber(j[k]), k);
    }
    QCOMPARE(j["fall_rate"].toDouble(), 0.0);
    // each episode says how it ended; a safety stop is counted apart from the falls
    const QJsonArray episodes = j["per_episode"].toArray();
    QCOMPARE(episodes.size(), 2);
    int fallen = 0, stopped = 0;
    for (const QJsonValue& e : episodes) {
      const QString outcome = e.toObject()["outcome"].toString();
      QCOMPARE(outcome, QString("completed"));  // seeded: both episodes walk their 2 s
      fallen += outcome == "fallen";
      stopped += outcome == "fault";
    }
    QCOMPARE(j["fall_rate"].toDouble(), fallen / 2.0);
    QCOMPARE(j["safety_stop_rate"].toDouble(), stopped / 2.0);
    // b's share over the episodes that stayed up: none may have, then there is no share
    const QJsonObject b = j["b_information"].toObject();
    QCOMPARE(b["falls"].toInt(), fallen);
    QCOMPARE(b["falls_with_b0_in_last_second_pct"].isNull(), fallen == 0);
    const int upright = b["upright_samples"].toInt();
    QCOMPARE(b["b0_share_upright_pct"].isNull(), upright == 0);
    if (upright > 0) QVERIFY(b["b0_share_upright_pct"].toDouble() >= 0 && b["b0_share_upright_pct"].toDouble() <= 100);
    // and over the falls' samples before their last second (50 samples a second)
    double walking_samples = 0;
    for (const QJsonValue& e : episodes) {
      const QJsonObject o = e.toObject();
      if (o["outcome"].toString() == "fallen") walking_samples += std::max(0.0, (o["seconds"].toDouble() - 1) * 50);
    }
    const int before = b["samples_before_last_second"].toInt();
    QVERIFY2(std::abs(before - walking_samples) <= 2 * fallen, qPrintable(QString::number(before)));
    QCOMPARE(b["b0_share_before_last_second_pct"].isNull(), before == 0);
    if (before > 0) QVERIFY(b["b0_share_before_last_second_pct"].toDouble() >= 0 && b["b0_share_before_last_second_pct"].toDouble() <= 100);
    QCOMPARE(j["tracking_error_rad"].toObject().size(), 4);
    QCOMPARE(j["zmp_support_pct"].toObject().size(), 5);
    QCOMPARE(j["cart_table_zmp_support_pct"].toObject().size(), 5);
    const QJsonObject c = j["compliance"].toObject();
    QCOMPARE(c["initial_force_n"].toDouble(), 40.0);
    QCOMPARE(c["leg"].toString(), QStringLiteral("right_thigh"));
    // the event fires on the first control step that starts at or after 0.4 s
    QVERIFY2(std::abs(c["applied_at_s"].toDouble() - 0.42) < 0.011, qPrintable(Describe(r)));
    const QJsonArray curve = c["force_curve"].toArray();
    QVERIFY(!curve.isEmpty());
    QVERIFY2(curve[0].toArray()[1].toDouble() > 10, "the first force of the curve is below 10 N");
    // the same check from 8 start phases: the count and the mean agree with the times listed
    const QJsonObject trials = j["compliance_trials"].toObject();
    QCOMPARE(trials["start_phases"].toInt(), 8);
    const QJsonArray times = trials["time_to_below_10n_s"].toArray();
    QCOMPARE(times.size(), 8);
    int met = 0;
    for (const QJsonValue& t : times) {
      if (t.isNull()) continue;
      ++met;
      QVERIFY(t.toDouble() > 0 && t.toDouble() <= 3.0);
    }
    QCOMPARE(trials["below_10n_within_3s"].toInt(), met);
    // per trial its peak force, bounded by the thigh's f_max, and above 10 N in a trial that
    // never got below it (0 is possible: an interaction ended within its first tick shows in
    // no sample's force); and whether the walk fell
    const QJsonArray peaks = trials["peak_force_n"].toArray(), fell = trials["fell"].toArray();
    QCOMPARE(peaks.size(), 8);
    QCOMPARE(fell.size(), 8);
    for (int k = 0; k < 8; ++k) {
      const double peak = peaks[k].toDouble();
      QVERIFY2(peak >= 0 && peak <= 300.0 + 1e-6, qPrintable(Describe(r)));
      if (times[k].isNull()) QVERIFY2(peak >= 10, qPrintable(Describe(r)));
      QVERIFY(fell[k].isBool());
    }
    QCOMPARE(trials["mean_time_to_below_10n_s"].isNull(), met == 0);
    // the censored mean counts the trials that stayed above 10 N as 3 s
    double censored = 0;
    for (const QJsonValue& t : times) censored += t.isNull() ? 3.0 : t.toDouble();
    QVERIFY(std::abs(trials["mean_time_censored_3s_s"].toDouble() - censored / 8) < 1e-9);
  }

  void framesAreWrittenAsPng() {
    QTemporaryDir frames(tmp_.filePath("frames-XXXXXX"));
    QVERIFY(frames.isValid());
    const Result r = Cli({"simulate", "--controller", "position", "--seconds", "0.3", "--frames", frames.path(), "--json"});
    QVERIFY2(r.code == 0, qPrintable(Describe(r)));
    const QStringList files = QDir(frames.path()).entryList({"*.png"}, QDir::Files, QDir::Name);
    QVERIFY2(files.size() >= 2, qPrintable(QString("%1 PNG files\n%2").arg(files.size()).arg(Describe(r))));
    for (const QString& name : files) {
      QFile f(QDir(frames.path()).filePath(name));
      QVERIFY(f.open(QIODevice::ReadOnly));
      const QByteArray head = f.read(8);
      QVERIFY2(head == QByteArray("\x89PNG\r\n\x1a\n", 8), qPrintable(name));
      QVERIFY(f.size() > 1000);  // a picture, not an empty file
    }
    // the JSON lists what it wrote
    const QJsonObject j = QJsonDocument::fromJson(r.out.toUtf8()).object();
    QCOMPARE(j["frames"].toArray().size(), files.size());
  }

 private:
  QTemporaryDir tmp_{ScratchTemplate()};
};

QTEST_GUILESS_MAIN(CliTest)
#include "cli_test.moc"
