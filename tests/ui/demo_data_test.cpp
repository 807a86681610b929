// First start (app/gui/demo_data): an empty database gets the demo patient and the paper's
// protocols, so that scripts/run.sh shows a working application at once; a database in use is
// left as it is; a broken protocol file is named and does not stop the others.
#include <QFile>
#include <QtTest>

#include "app/gui/demo_data.h"
#include "database/patient_repository.h"
#include "database/protocol_repository.h"
#include "tests/ui/ui_fixture.h"

using namespace exo;

class DemoDataTest : public QObject {
  Q_OBJECT
 private slots:
  void emptyDatabaseGetsTheDemoPatientAndThePapersProtocols() {
    test::UiFixture f(/*seed=*/false);
    const std::string dir = std::string(EXO_RESOURCE_DIR) + "/protocols";
    const gui::SeedReport first = gui::seedDemoData(*f.db, dir, "test");
    QVERIFY(first.seeded);
    QVERIFY2(first.errors.empty(), first.errors.c_str());
    const auto patients = PatientRepository(*f.db).List();
    QCOMPARE(patients.size(), std::size_t{1});
    QCOMPARE(patients.front().code, std::string("DEMO-001"));
    for (const char* name : {"Experiment 1", "Experiment 2", "Test 1", "Test 2", "Compliance check"}) {
      QVERIFY2(ProtocolRepository(*f.db).FindByName(name).has_value(), name);
    }
    QCOMPARE(first.protocols_added, static_cast<int>(ProtocolRepository(*f.db).List().size()));

    // the second start changes nothing
    const gui::SeedReport second = gui::seedDemoData(*f.db, dir, "test");
    QVERIFY(!second.seeded);
    QCOMPARE(PatientRepository(*f.db).List().size(), std::size_t{1});
    QCOMPARE(static_cast<int>(ProtocolRepository(*f.db).List().size()), first.protocols_added);
  }

  void brokenProtocolFileIsNamedAndTheOthersAreAdded() {
    test::UiFixture f(/*seed=*/false);
    const QString dir = f.dir.filePath(QStringLiteral("protocols"));
    QDir().mkpath(dir);
    QVERIFY(QFile::copy(QStringLiteral(EXO_RESOURCE_DIR "/protocols/test1.json"), dir + QStringLiteral("/test1.json")));
    QFile broken(dir + QStringLiteral("/broken.json"));
    QVERIFY(broken.open(QIODevice::WriteOnly));
    broken.write("{\"name\": \"half a protocol\", \"events\": [");
    broken.close();
    const gui::SeedReport r = gui::seedDemoData(*f.db, dir.toStdString(), "test");
    QVERIFY(r.seeded);
    QCOMPARE(r.protocols_added, 1);
    QVERIFY2(r.errors.find("broken.json") != std::string::npos, r.errors.c_str());
    QVERIFY(ProtocolRepository(*f.db).FindByName("Test 1").has_value());
  }
};

QTEST_MAIN(DemoDataTest)
#include "demo_data_test.moc"
