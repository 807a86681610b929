#pragma once
// The front of both command-line programs (exobalance-cli, exobalance-lab): finds the command
// in the table (command_table.h), checks its options against it, places --db, runs it, and turns
// UsageError into exit code 2. main() of each program is one call of RunProgram.

#include <string>
#include <string_view>
#include <vector>

namespace exo::cli {

enum class Program;

/// A command's entry point: gets the subcommand (if any) and the options, returns the exit code,
/// throws UsageError for bad input.
using CommandHandler = int (*)(const std::vector<std::string>&);

/// The entry point of `command` (either program's), or nullptr.
CommandHandler FindHandler(std::string_view command);

/// Runs `argv[1..]` as a command of `program`; returns the exit code (0 done, 1 failed while
/// running, 2 bad input: unknown command, option or value, with a message on stderr).
/// --db FILE may come before the command, between it and its subcommand, or after them; a
/// clinic command without --db gets DefaultDatabasePath() (database/database_location.h).
int RunProgram(Program program, int argc, char** argv);

}  // namespace exo::cli
