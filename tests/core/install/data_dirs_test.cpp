// data_dirs: the environment overrides the lookup; a program in a build tree (no
// ../share/exobalance next to it) finds the source tree's resources and models; the
// executable's folder is the running program's. The installed layout is tests/install's.

#include "core/install/data_dirs.h"

#include <QCoreApplication>
#include <QtTest>
#include <cstdlib>
#include <filesystem>

namespace exo {

class DataDirsTest : public QObject {
  Q_OBJECT

 private slots:
  void init() {
    unsetenv("EXO_RESOURCE_DIR");
    unsetenv("EXO_MODELS_DIR");
  }

  void executableDirIsThisProgramsFolder() {
    QCOMPARE(QString::fromStdString(ExecutableDir()), QCoreApplication::applicationDirPath());
  }

  void buildTreeProgramFindsTheSourceTree() {
    QCOMPARE(std::filesystem::path(ResourceDir()), std::filesystem::path(EXO_RESOURCE_DIR));
    QCOMPARE(std::filesystem::path(ModelsDir()), std::filesystem::path(EXO_MODELS_DIR));
    QVERIFY(std::filesystem::is_regular_file(ResourceDir() + "/model/exo_human.xml"));
    QVERIFY(std::filesystem::is_regular_file(ModelsDir() + "/bdmg/bdmg.policy"));
  }

  void environmentOverridesTheLookup() {
    setenv("EXO_RESOURCE_DIR", "/opt/site/resources", 1);
    setenv("EXO_MODELS_DIR", "/opt/site/models", 1);
    QCOMPARE(ResourceDir(), std::string("/opt/site/resources"));
    QCOMPARE(ModelsDir(), std::string("/opt/site/models"));
    setenv("EXO_RESOURCE_DIR", "", 1);  // empty: as if not set
    QCOMPARE(std::filesystem::path(ResourceDir()), std::filesystem::path(EXO_RESOURCE_DIR));
  }
};

}  // namespace exo

QTEST_GUILESS_MAIN(exo::DataDirsTest)
#include "data_dirs_test.moc"
