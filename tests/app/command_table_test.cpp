// The command table (app/cli/command_table.h) is the one source of the programs' options:
// every command's own parser accepts exactly the table's options (its unknown-option error lists
// them, or is the table's own), and README.md's "Command line" section holds the help text the
// table generates, so that neither can drift from the code.
#include <QFile>
#include <QtTest>

#include <set>
#include <string>
#include <vector>

#include "app/cli/cli_args.h"
#include "app/cli/command_table.h"
#include "app/cli/program.h"

namespace {

using exo::cli::CommandSpec;

const char* kNotAnOption = "--zz-not-an-option";

// the options a command's own parser names in "unknown option '--x'; options: --a --b"
std::set<std::string> ListedOptions(const std::string& message) {
  std::set<std::string> names;
  const std::size_t at = message.find("; options:");
  if (at == std::string::npos) return names;
  std::size_t i = at + 10;
  while (i < message.size()) {
    const std::size_t start = message.find("--", i);
    if (start == std::string::npos) break;
    const std::size_t end = message.find_first_of(" \n", start);
    names.insert(message.substr(start + 2, end == std::string::npos ? end : end - start - 2));
    i = end == std::string::npos ? message.size() : end;
  }
  return names;
}

// the "## Command line" section of README.md, up to the next "## "
QString CommandLineSection() {
  QFile f(QStringLiteral(EXO_SOURCE_DIR "/README.md"));
  if (!f.open(QIODevice::ReadOnly)) return {};
  const QString text = QString::fromUtf8(f.readAll());
  const qsizetype begin = text.indexOf(QStringLiteral("\n## Command line\n"));
  if (begin < 0) return {};
  const qsizetype end = text.indexOf(QStringLiteral("\n## "), begin + 5);
  return text.mid(begin, end < 0 ? -1 : end - begin);
}

}  // namespace

class CommandTableTest : public QObject {
  Q_OBJECT

 private slots:
  void everyCommandParsesExactlyTheTablesOptions() {
    QVERIFY(!exo::cli::CommandSpecs().empty());
    for (const CommandSpec& spec : exo::cli::CommandSpecs()) {
      const std::string line = spec.command + (spec.sub.empty() ? "" : " " + spec.sub);
      const exo::cli::CommandHandler handler = exo::cli::FindHandler(spec.command);
      QVERIFY2(handler != nullptr, line.c_str());
      std::vector<std::string> argv;
      if (!spec.sub.empty()) argv.push_back(spec.sub);
      argv.insert(argv.end(), {kNotAnOption, "1"});
      std::string message;
      try {
        handler(argv);
      } catch (const exo::cli::UsageError& e) {
        message = e.what();
      }
      QVERIFY2(message.find(std::string("unknown option '") + kNotAnOption + "'") !=
                   std::string::npos,
               (line + ": " + message).c_str());
      const std::set<std::string> listed = ListedOptions(message);
      if (listed.empty()) {  // the command parses with the table itself (Args(argv, spec))
        QVERIFY2(message.find(exo::cli::Synopsis(spec)) != std::string::npos,
                 (line + ": " + message).c_str());
        continue;
      }
      std::set<std::string> table;
      for (const exo::cli::OptionSpec& o : spec.options) table.insert(o.name);
      std::string diff;
      for (const std::string& n : table) {
        if (!listed.count(n)) diff += " table-only --" + n;
      }
      for (const std::string& n : listed) {
        if (!table.count(n)) diff += " parser-only --" + n;
      }
      QVERIFY2(diff.empty(), (line + ":" + diff).c_str());
    }
  }

  void everyOptionIsNamedOnce() {
    for (const CommandSpec& spec : exo::cli::CommandSpecs()) {
      std::set<std::string> seen;
      for (const exo::cli::OptionSpec& o : spec.options) {
        QVERIFY2(seen.insert(o.name).second, (spec.command + " " + spec.sub + ": --" + o.name).c_str());
      }
    }
  }

  void readmeHoldsTheGeneratedUsage() {
    const QString section = CommandLineSection();
    QVERIFY2(!section.isEmpty(), "README.md has no '## Command line' section");
    for (exo::cli::Program program : {exo::cli::Program::kClinic, exo::cli::Program::kLab}) {
      const QString usage = QString::fromStdString(exo::cli::Usage(program));
      QVERIFY2(section.contains(usage),
               qPrintable("README's Command line section lacks, verbatim, the output of '" +
                          QString::fromLatin1(exo::cli::ProgramName(program).data()) +
                          " help':\n" + usage));
    }
  }

  void unknownOptionErrorShowsTheSynopsis() {
    const CommandSpec& spec = *exo::cli::FindCommandSpec("export", "");
    try {
      exo::cli::Args({"--session", "1", "--colour", "red"}, spec);
      QFAIL("no error for an unknown option");
    } catch (const exo::cli::UsageError& e) {
      const std::string m = e.what();
      QVERIFY2(m.find("--colour") != std::string::npos, m.c_str());
      QVERIFY2(m.find(exo::cli::Synopsis(spec)) != std::string::npos, m.c_str());
    }
    try {
      exo::cli::Args({"--format", "csv", "--out", "x"}, spec);
      QFAIL("no error for a missing required option");
    } catch (const exo::cli::UsageError& e) {
      QVERIFY2(std::string(e.what()).find("--session N is required") != std::string::npos, e.what());
    }
  }
};

QTEST_GUILESS_MAIN(CommandTableTest)
#include "command_table_test.moc"
