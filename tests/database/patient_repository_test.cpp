// Patients: round trip of every field, edits with their audit text, removal rules, and the
// validation of each field at its boundaries (data-driven).

#include "database/patient_repository.h"

#include <QTemporaryDir>
#include <QtTest>
#include <cmath>
#include <limits>
#include <string>

#include "database/database.h"
#include "database/session_repository.h"
#include "database/validation.h"
#include "tests/database/test_support.h"

using namespace exo;
using exo::test::DbPath;
using exo::test::MakePatient;
using exo::test::QueryInt;

namespace {

bool SamePatient(const Patient& a, const Patient& b) {
  return a.code == b.code && a.name == b.name && a.birth_year == b.birth_year && a.sex == b.sex &&
         a.height_m == b.height_m && a.weight_kg == b.weight_kg &&
         a.thigh_length_m == b.thigh_length_m && a.shank_length_m == b.shank_length_m &&
         a.diagnosis == b.diagnosis && a.affected_side == b.affected_side && a.notes == b.notes;
}

}  // namespace

class PatientRepositoryTest : public QObject {
  Q_OBJECT

 private slots:
  void init() {
    dir_ = std::make_unique<QTemporaryDir>();
    db_ = std::make_unique<Database>(DbPath(*dir_));
  }
  void cleanup() {
    db_.reset();
    dir_.reset();
  }

  void addFindListRoundTrip() {
    PatientRepository patients(*db_);
    Patient a = MakePatient("P002");
    Patient b = MakePatient("P001");
    b.sex = Sex::kMale;
    b.affected_side = AffectedSide::kBoth;
    b.thigh_length_m.reset();  // not measured: stored as NULL, read back unset
    const int64_t ida = patients.Add(a, "therapist");
    const int64_t idb = patients.Add(b, "therapist");
    QVERIFY(ida > 0 && idb > 0 && ida != idb);

    const Patient ra = patients.Get(ida);
    QVERIFY(SamePatient(ra, a));
    QCOMPARE(ra.id, ida);
    QVERIFY(!ra.created_at.empty());
    QCOMPARE(ra.created_at, ra.updated_at);
    const Patient rb = patients.Get(idb);
    QVERIFY(SamePatient(rb, b));
    QVERIFY(!rb.thigh_length_m.has_value());

    QCOMPARE(patients.FindByCode("p002")->id, ida);  // codes are case-insensitive
    QVERIFY(!patients.Find(9999).has_value());
    QVERIFY_THROWS_EXCEPTION(DatabaseError, patients.Get(9999));

    const std::vector<Patient> all = patients.List();
    QCOMPARE(all.size(), std::size_t{2});
    QCOMPARE(all[0].code, std::string("P001"));  // ordered by code
    QCOMPARE(all[1].code, std::string("P002"));
  }

  void updateStoresChangesAndAuditsThem() {
    PatientRepository patients(*db_);
    const int64_t id = patients.Add(MakePatient(), "therapist");
    Patient p = patients.Get(id);
    QVERIFY(!patients.Update(p, "therapist"));  // nothing changed: nothing written
    QCOMPARE(QueryInt(*db_, "SELECT count(*) FROM audit_log"), int64_t{1});

    p.height_m = 1.70;
    p.notes = "second visit";
    p.shank_length_m.reset();
    QVERIFY(patients.Update(p, "dr. who"));
    const Patient r = patients.Get(id);
    QVERIFY(SamePatient(r, p));
    QVERIFY(!r.shank_length_m.has_value());

    Statement audit = db_->Prepare(
        "SELECT who, action, change FROM audit_log WHERE table_name = 'patients' ORDER BY id DESC");
    QVERIFY(audit.Step());
    QCOMPARE(audit.Text(0), std::string("dr. who"));
    QCOMPARE(audit.Text(1), std::string("update"));
    QCOMPARE(audit.Text(2),
             std::string("patient P001: height_m 1.68 -> 1.7; shank_length_m 0.41 -> unset; "
                         "notes changed"));

    p.id = 4242;
    QVERIFY_THROWS_EXCEPTION(DatabaseError, patients.Update(p, "therapist"));
  }

  void codeIsUnique() {
    PatientRepository patients(*db_);
    const int64_t first = patients.Add(MakePatient("P001"), "therapist");
    try {
      patients.Add(MakePatient("p001"), "therapist");
      QFAIL("a duplicate code was accepted");
    } catch (const ValidationError& e) {
      QCOMPARE(e.field(), std::string("code"));
      QVERIFY2(QString(e.what()).contains("'p001' is already used"), e.what());
    }
    const int64_t second = patients.Add(MakePatient("P002"), "therapist");
    Patient p = patients.Get(second);
    p.code = "P001";
    QVERIFY_THROWS_EXCEPTION(ValidationError, patients.Update(p, "therapist"));
    QCOMPARE(patients.Get(second).code, std::string("P002"));
    // changing the case of one's own code is not a conflict
    Patient own = patients.Get(first);
    own.code = "p001";
    QVERIFY(patients.Update(own, "therapist"));
    QCOMPARE(QueryInt(*db_, "SELECT count(*) FROM patients"), int64_t{2});
  }

  void removeDeletesOnlyPatientsWithoutSessions() {
    PatientRepository patients(*db_);
    const int64_t keep = patients.Add(MakePatient("P001"), "therapist");
    const int64_t drop = patients.Add(MakePatient("P002"), "therapist");
    SessionPlan plan;
    plan.patient_id = keep;
    plan.params = exo::test::MakeParams();
    SessionRepository(*db_).CreatePlanned(plan, "therapist");

    try {
      patients.Remove(keep, "therapist");
      QFAIL("a patient with sessions was deleted");
    } catch (const DatabaseError& e) {
      QVERIFY2(QString(e.what()).contains("has 1 session"), e.what());
    }
    QVERIFY(patients.Find(keep).has_value());
    patients.Remove(drop, "therapist");
    QVERIFY(!patients.Find(drop).has_value());
    QVERIFY_THROWS_EXCEPTION(DatabaseError, patients.Remove(drop, "therapist"));
  }

  void validation_data() {
    QTest::addColumn<QString>("field");
    QTest::addColumn<double>("value");
    QTest::addColumn<bool>("valid");
    QTest::addColumn<QString>("expected");  // part of the error message

    const double nan = std::numeric_limits<double>::quiet_NaN();
    const int year = CurrentUtcYear();
    QTest::newRow("height min") << "height_m" << 0.5 << true << "";
    QTest::newRow("height below") << "height_m" << 0.499 << false
                                  << "patient height_m = 0.499 is outside [0.5, 2.5] m";
    QTest::newRow("height max") << "height_m" << 2.5 << true << "";
    QTest::newRow("height above") << "height_m" << 2.501 << false << "height_m = 2.501";
    QTest::newRow("height nan") << "height_m" << nan << false << "height_m = nan";
    QTest::newRow("weight min") << "weight_kg" << 20.0 << true << "";
    QTest::newRow("weight below") << "weight_kg" << 19.9 << false
                                  << "patient weight_kg = 19.9 is outside [20, 300] kg";
    QTest::newRow("weight max") << "weight_kg" << 300.0 << true << "";
    QTest::newRow("weight above") << "weight_kg" << 300.5 << false << "[20, 300] kg";
    QTest::newRow("birth year min") << "birth_year" << 1900.0 << true << "";
    QTest::newRow("birth year below")
        << "birth_year" << 1899.0 << false << "patient birth_year = 1899 is outside [1900, ";
    QTest::newRow("birth year now") << "birth_year" << double(year) << true << "";
    QTest::newRow("birth year future")
        << "birth_year" << double(year + 1) << false << QString("birth_year = %1").arg(year + 1);
    QTest::newRow("thigh min") << "thigh_length_m" << 0.15 << true << "";
    QTest::newRow("thigh below") << "thigh_length_m" << 0.149 << false
                                 << "patient thigh_length_m = 0.149 is outside [0.15, 0.8] m";
    QTest::newRow("thigh max") << "thigh_length_m" << 0.8 << true << "";
    QTest::newRow("shank above") << "shank_length_m" << 0.81 << false << "shank_length_m = 0.81";
    QTest::newRow("shank min") << "shank_length_m" << 0.15 << true << "";
    QTest::newRow("code empty") << "code" << 0.0 << false << "patient code is empty";
    QTest::newRow("code blank") << "code" << 1.0 << false << "patient code is empty";
    QTest::newRow("code padded") << "code" << 2.0 << false << "starts or ends with a blank";
    QTest::newRow("code 32 chars") << "code" << 32.0 << true << "";
    QTest::newRow("code 33 chars") << "code" << 33.0 << false << "has 33 characters";
  }

  void validation() {
    QFETCH(QString, field);
    QFETCH(double, value);
    QFETCH(bool, valid);
    QFETCH(QString, expected);

    Patient p = MakePatient();
    if (field == "height_m") {
      p.height_m = value;
    } else if (field == "weight_kg") {
      p.weight_kg = value;
    } else if (field == "birth_year") {
      p.birth_year = static_cast<int>(value);
    } else if (field == "thigh_length_m") {
      p.thigh_length_m = value;
    } else if (field == "shank_length_m") {
      p.shank_length_m = value;
    } else if (field == "code") {
      // value selects the case: 0 empty, 1 blank, 2 padded, else a code of that length
      p.code = value == 0   ? ""
               : value == 1 ? "   "
               : value == 2 ? " P1"
                            : std::string(int(value), 'X');
    }
    PatientRepository patients(*db_);
    if (valid) {
      const int64_t id = patients.Add(p, "therapist");
      QVERIFY(patients.Find(id).has_value());
      return;
    }
    try {
      patients.Add(p, "therapist");
      QFAIL("invalid patient accepted");
    } catch (const ValidationError& e) {
      QCOMPARE(QString::fromStdString(e.field()), field);
      QVERIFY2(QString(e.what()).contains(expected), e.what());
    }
    // nothing was written, not even an audit row
    QCOMPARE(QueryInt(*db_, "SELECT count(*) FROM patients"), int64_t{0});
    QCOMPARE(QueryInt(*db_, "SELECT count(*) FROM audit_log"), int64_t{0});
  }

  void updateIsValidatedToo() {
    PatientRepository patients(*db_);
    const int64_t id = patients.Add(MakePatient(), "therapist");
    Patient p = patients.Get(id);
    p.weight_kg = 301;
    QVERIFY_THROWS_EXCEPTION(ValidationError, patients.Update(p, "therapist"));
    QCOMPARE(patients.Get(id).weight_kg, 64.5);
  }

 private:
  std::unique_ptr<QTemporaryDir> dir_;
  std::unique_ptr<Database> db_;
};

QTEST_GUILESS_MAIN(PatientRepositoryTest)
#include "patient_repository_test.moc"
