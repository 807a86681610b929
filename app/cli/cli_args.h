#pragma once
// Command-line options of exobalance-cli: "--name value" pairs and "--flag" switches.

#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/wiring/controllers.h"

namespace exo::cli {

struct CommandSpec;  // app/cli/command_table.h

/// A usage error: the CLI prints the message and exits with code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Parsed options of one subcommand. Every accessor validates and throws UsageError naming
/// the option, the value and the expected range.
class Args {
 public:
  /// `flags` are the switches that take no value; every other "--name" takes one.
  Args(const std::vector<std::string>& argv, const std::set<std::string>& known_options,
       const std::set<std::string>& flags);
  /// Parses `argv` (the arguments after the command and subcommand) against the table's line
  /// `spec`. UsageError, naming the problem and showing the synopsis: an unknown option, an option
  /// without its value, a required option missing, too few or too many positional arguments.
  Args(const std::vector<std::string>& argv, const CommandSpec& spec);
  bool Flag(const std::string& name) const { return flags_.count(name) > 0; }
  bool Has(const std::string& name) const { return values_.count(name) > 0; }
  std::string String(const std::string& name, const std::string& fallback) const;
  std::optional<std::string> Optional(const std::string& name) const;
  double Number(const std::string& name, double fallback, double lo, double hi) const;
  long long Integer(const std::string& name, long long fallback, long long lo, long long hi) const;
  /// The arguments that are not options, in order (only with a CommandSpec that has them).
  const std::vector<std::string>& Positionals() const { return positionals_; }

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
  std::vector<std::string> positionals_;
};

/// The --wearer option (auto, reference or bdmg; default auto). Throws UsageError otherwise.
app::WearerChoice WearerOption(const Args& args);
/// The --trajectory option (learned or clip; default learned). Throws UsageError otherwise.
app::TrajectoryChoice TrajectoryOption(const Args& args);
/// The --strength option, the wearer's own hip and knee torque in % of a healthy adult's
/// (0-100; default `fallback_share` x 100), as a share in [0, 1]. Throws UsageError out of range.
double StrengthOption(const Args& args, double fallback_share);

}  // namespace exo::cli
