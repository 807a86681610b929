#pragma once
// The one table of the command-line programs' commands and options (issue 20 §6). The parser
// (Args), `help`, the error for an unknown option and the README's "Command line" section are
// generated from it or tested against it (tests/app/command_table_test.cpp).

#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace exo::cli {

/// The two programs: the clinic's (exobalance-cli) and the research lab's (exobalance-lab).
enum class Program { kClinic, kLab };

/// "exobalance-cli" or "exobalance-lab".
std::string_view ProgramName(Program program);

/// One option: "--name VALUE", or a switch "--name" when `value` is empty.
struct OptionSpec {
  std::string name;       ///< without the leading "--"
  std::string value;      ///< placeholder in the usage ("FILE", "csv|json|mot"); empty: a switch
  bool required = false;  ///< shown without brackets; Args refuses the command without it
};

/// One usage line: a command, its subcommand (empty when it has none), its options, and the
/// arguments that are not options (dtw's A B, import's FILE).
struct CommandSpec {
  Program program = Program::kClinic;
  std::string command;
  std::string sub;
  std::vector<OptionSpec> options;
  std::string positionals;  ///< shown after the options ("A B"); empty when none
  std::size_t min_positionals = 0;
  std::size_t max_positionals = 0;  ///< kAnyCount: no upper limit
  std::string note;                 ///< a short remark after the synopsis; may be empty
  /// True when --db names the clinic database: it defaults to DefaultDatabasePath().
  bool clinic_database = false;

  static constexpr std::size_t kAnyCount = std::numeric_limits<std::size_t>::max();
};

/// Every command of both programs, in the order of the usage text.
const std::vector<CommandSpec>& CommandSpecs();

/// The line of `command` `sub` ("" for a command without subcommands), or nullptr.
const CommandSpec* FindCommandSpec(std::string_view command, std::string_view sub);

/// The subcommands of `command`, in table order (empty for a command without any).
std::vector<std::string> Subcommands(std::string_view command);

/// The program that has `command`, or nullptr-like false when none has it.
bool FindProgram(std::string_view command, Program* program);

/// "export --session N --format csv|json|mot --out FILE [--degrees] ..." (no program name),
/// wrapped at 100 columns with continuation lines indented under the first option.
std::string Synopsis(const CommandSpec& spec);

/// The help text of `program`: one synopsis per command, the note of --db. Ends with '\n'.
std::string Usage(Program program);

}  // namespace exo::cli
