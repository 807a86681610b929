#pragma once
// The clinical-record subcommands of exobalance-cli (patients, protocols, sessions, trial
// reports, exports). Each returns the process exit code; UsageError -> 2, as in commands.h.

#include <string>
#include <vector>

namespace exo::cli {

/// patient add | edit | list | show
int PatientCommand(const std::vector<std::string>& args);
/// protocol import | list | show
int ProtocolCommand(const std::vector<std::string>& args);
/// session run | list | show
int SessionCommand(const std::vector<std::string>& args);
/// report: the controller comparison of chosen sessions as PDF and CSV
int ReportCommand(const std::vector<std::string>& args);
/// export: one session's samples, events, metrics and parameters as CSV or JSON
int ExportCommand(const std::vector<std::string>& args);
/// import BUNDLE.json: a session bundle of `export --format json` into this database
int ImportCommand(const std::vector<std::string>& args);
/// dtw A B: the DTW distance of two series (core/metrics/dtw.h)
int DtwCommand(const std::vector<std::string>& args);

}  // namespace exo::cli
