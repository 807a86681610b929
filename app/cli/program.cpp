#include "app/cli/program.h"

#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "app/cli/cli_args.h"
#include "app/cli/clinic_commands.h"
#include "app/cli/command_table.h"
#include "app/cli/commands.h"
#include "app/cli/recognizer_commands.h"
#include "database/database_error.h"
#include "database/database_location.h"

namespace exo::cli {
namespace {

const std::map<std::string, CommandHandler, std::less<>>& Handlers() {
  static const std::map<std::string, CommandHandler, std::less<>> handlers = {
      {"patient", PatientCommand},   {"protocol", ProtocolCommand},
      {"session", SessionCommand},   {"report", ReportCommand},
      {"export", ExportCommand},     {"import", ImportCommand},
      {"dtw", DtwCommand},           {"simulate", Simulate},
      {"train", Train},              {"evaluate", Evaluate},
      {"plot-training", PlotTraining}, {"reference-dynamics", ReferenceDynamicsCommand},
      {"dataset", DatasetCommand},   {"recognizer", RecognizerCommand},
      {"corrector", CorrectorCommand}, {"learned-gait", LearnedGait}};
  return handlers;
}

// Takes "--db FILE" off the front of `args` (before the command or the subcommand).
void TakeLeadingDb(std::vector<std::string>& args, std::vector<std::string>& db) {
  while (args.size() >= 1 && args[0] == "--db") {
    if (args.size() < 2) throw UsageError("option '--db' needs a value (FILE)");
    if (!db.empty()) throw UsageError("option '--db' is given twice");
    db = {args[0], args[1]};
    args.erase(args.begin(), args.begin() + 2);
  }
}

int Dispatch(Program program, std::vector<std::string> args) {
  std::vector<std::string> db;
  TakeLeadingDb(args, db);
  if (args.empty()) throw UsageError("no command given\n" + Usage(program));
  const std::string command = args[0];
  args.erase(args.begin());
  if (command == "help" || command == "--help") {
    std::cout << Usage(program);
    return 0;
  }
  Program owner = program;
  if (!FindProgram(command, &owner) || !Handlers().count(command)) {
    throw UsageError("unknown command '" + command + "'\n" + Usage(program));
  }
  if (owner != program) {
    throw UsageError("'" + command + "' is a command of " + std::string(ProgramName(owner)) +
                     ": run '" + std::string(ProgramName(owner)) + " " + command + "'");
  }
  const std::vector<std::string> subs = Subcommands(command);
  std::string sub;
  if (!subs.empty()) {
    TakeLeadingDb(args, db);
    std::string list;
    for (const std::string& s : subs) list += (list.empty() ? "" : ", ") + s;
    // a command with subcommands may also have a line of its own ("report" and "report progress")
    const bool bare = FindCommandSpec(command, "") != nullptr &&
                      (args.empty() || FindCommandSpec(command, args[0]) == nullptr);
    if (!bare && (args.empty() || FindCommandSpec(command, args[0]) == nullptr)) {
      throw UsageError(command + " needs a subcommand: " + list +
                       (args.empty() ? std::string() : ", got '" + args[0] + "'"));
    }
    if (!bare) {
      sub = args[0];
      args.erase(args.begin());
    }
  }
  const CommandSpec& spec = *FindCommandSpec(command, sub);
  args.insert(args.end(), db.begin(), db.end());
  const Args checked(args, spec);  // the table's options only; throws UsageError
  if (spec.clinic_database && !checked.Has("db")) {
    try {
      args.insert(args.end(), {"--db", DefaultDatabasePath()});
    } catch (const DatabaseError& e) {
      throw UsageError(std::string(e.what()) + "; give --db FILE");
    }
  }
  if (!sub.empty()) args.insert(args.begin(), sub);
  return Handlers().at(command)(args);
}

}  // namespace

CommandHandler FindHandler(std::string_view command) {
  const auto it = Handlers().find(command);
  return it == Handlers().end() ? nullptr : it->second;
}

int RunProgram(Program program, int argc, char** argv) {
  const std::string name(ProgramName(program));
  const std::vector<std::string> args(argv + 1, argv + argc);
  std::string command;  // for the message: the first argument that is not --db FILE
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--db") {
      ++i;
      continue;
    }
    command = args[i];
    break;
  }
  try {
    return Dispatch(program, args);
  } catch (const UsageError& e) {
    std::cerr << name << (command.empty() ? "" : " " + command) << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << name << (command.empty() ? "" : " " + command) << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace exo::cli
