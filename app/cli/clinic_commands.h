#pragma once
// The clinical-record subcommands of exobalance-cli (patients, protocols, sessions, trial
// reports, exports). Each returns the process exit code; UsageError -> 2, as in commands.h.

#include <string>
#include <vector>

namespace exo::cli {

/// patient add | list
int PatientCommand(const std::vector<std::string>& args);
/// protocol import | list
int ProtocolCommand(const std::vector<std::string>& args);
/// session run | list | show
int SessionCommand(const std::vector<std::string>& args);
/// report: the controller comparison of chosen sessions as PDF and CSV
int ReportCommand(const std::vector<std::string>& args);
/// export: one session's samples, events, metrics and parameters as CSV or JSON
int ExportCommand(const std::vector<std::string>& args);

}  // namespace exo::cli
