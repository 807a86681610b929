// Schema migration 4 (database/migrations.cpp) on a real SQLite file built at schema 3: the
// support_pct_* metrics stored before Table 11 moved to foot pressure keep their numbers under
// the cart-table ZMP's name, with an audit row per session; samples gain the CoP's support scale,
// NULL (NaN) in old rows and stored for new ones (issue 25 §1).
#include <sqlite3.h>

#include <QTemporaryDir>
#include <QtTest>
#include <cmath>
#include <map>
#include <string>

#include "database/database.h"
#include "database/metric_repository.h"
#include "database/migrations.h"
#include "database/sample_repository.h"
#include "tests/database/test_support.h"

using namespace exo;
using exo::test::DbPath;
using exo::test::QueryInt;
using exo::test::QueryText;

namespace {

// a raw connection: the file as schema 3 of an earlier build wrote it
struct RawDb {
  sqlite3* db = nullptr;
  explicit RawDb(const std::string& path) { sqlite3_open(path.c_str(), &db); }
  ~RawDb() { sqlite3_close(db); }
  int Exec(const std::string& sql) { return sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr); }
};

// one schema-3 sample row of session `session` at `tick` with the cart-table ZMP's scale `scale`
std::string OldSample(int session, int tick, double scale) {
  return "INSERT INTO samples (session_id, tick, time_s, zmp_support_scale, support_points, "
         "force_leg, flags) VALUES (" + std::to_string(session) + ", " + std::to_string(tick) +
         ", " + std::to_string(0.02 * tick) + ", " + std::to_string(scale) + ", 4, -1, 1)";
}

}  // namespace

class SupportMeasureMigrationTest : public QObject {
  Q_OBJECT
 private slots:
  void schemaThreeSessionsAreLabelledWithTheCartTableZmp() {
    QTemporaryDir dir;
    const std::string path = DbPath(dir);
    {
      RawDb raw(path);
      for (int v = 0; v < 3; ++v) {
        QCOMPARE(raw.Exec(std::string(Migrations()[v].sql)), SQLITE_OK);
      }
      QCOMPARE(raw.Exec("PRAGMA application_id = " + std::to_string(Database::kApplicationId) +
                        "; PRAGMA user_version = 3"),
               SQLITE_OK);
      // session 1 has Table 11 metrics (computed on the cart-table ZMP then), session 2 none
      QCOMPARE(raw.Exec("INSERT INTO sessions (id, status, planned_at) VALUES "
                        "(1, 'completed', 'x'), (2, 'planned', 'x')"),
               SQLITE_OK);
      QCOMPARE(raw.Exec("INSERT INTO metrics (session_id, name, value, unit) VALUES "
                        "(1, 'support_pct_20', 1.5, '%'), (1, 'support_pct_100', 4.25, '%'), "
                        "(1, 'peak_force', 55, 'N')"),
               SQLITE_OK);
      QCOMPARE(raw.Exec(OldSample(1, 0, 0.5)), SQLITE_OK);
      QCOMPARE(raw.Exec(OldSample(1, 1, 1.5)), SQLITE_OK);
    }
    Database db(path);
    QCOMPARE(db.schema_version(), LatestSchemaVersion());
    QVERIFY(LatestSchemaVersion() >= 4);

    // the numbers stay, under the measure they were computed on; other metrics are untouched
    std::map<std::string, double> metrics;
    for (const MetricValue& m : MetricRepository(db).Read(1)) metrics[m.name] = m.value;
    QCOMPARE(metrics.count("support_pct_20"), std::size_t{0});
    QCOMPARE(metrics.count("support_pct_100"), std::size_t{0});
    QCOMPARE(metrics.at("cart_table_support_pct_20"), 1.5);
    QCOMPARE(metrics.at("cart_table_support_pct_100"), 4.25);
    QCOMPARE(metrics.at("peak_force"), 55.0);
    QVERIFY(MetricRepository(db).Read(2).empty());

    // one audit row, for the relabelled session only
    QCOMPARE(QueryInt(db, "SELECT count(*) FROM audit_log WHERE who = 'schema migration 4'"),
             int64_t{1});
    QCOMPARE(QueryInt(db, "SELECT row_id FROM audit_log WHERE who = 'schema migration 4'"),
             int64_t{1});
    QVERIFY(QueryText(db, "SELECT change FROM audit_log WHERE who = 'schema migration 4'")
                .find("cart-table ZMP") != std::string::npos);

    // old samples have no CoP scale (NaN); their cart-table ZMP's scale is kept
    SampleRepository samples(db);
    const std::vector<Sample> old = samples.ReadSamples(1);
    QCOMPARE(old.size(), std::size_t{2});
    QVERIFY(std::isnan(old[0].cop_support_scale) && std::isnan(old[1].cop_support_scale));
    QCOMPARE(old[1].zmp_support_scale, 1.5);

    // a sample recorded now stores its CoP scale (+inf, no loaded sole, included)
    Sample s = test::MakeSample(7);
    samples.AppendSample(1, 2, s);
    s.cop_support_scale = std::numeric_limits<double>::infinity();
    samples.AppendSample(1, 3, s);
    const std::vector<Sample> now = samples.ReadSamples(1);
    QCOMPARE(now.size(), std::size_t{4});
    QCOMPARE(now[2].cop_support_scale, test::MakeSample(7).cop_support_scale);
    QVERIFY(std::isinf(now[3].cop_support_scale));
  }
};

QTEST_GUILESS_MAIN(SupportMeasureMigrationTest)
#include "support_measure_migration_test.moc"
