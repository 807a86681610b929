#pragma once
// The abnormal command recognizer / corrector subcommands of exobalance-cli (paper §3-§4):
// process data, the two prediction networks, the PSO-distilled corrector. Each returns the
// process exit code; UsageError -> 2, as in commands.h.

#include <string>
#include <vector>

namespace exo::cli {

/// dataset collect | summary: BDMG transitions into a process database (Table 3, §3.2)
int DatasetCommand(const std::vector<std::string>& args);
/// recognizer train | evaluate: the balance and compliance prediction networks (Tables 4-5)
int RecognizerCommand(const std::vector<std::string>& args);
/// corrector train | evaluate: PSO corrections (Table 6) and the corrector network (Table 7)
int CorrectorCommand(const std::vector<std::string>& args);

}  // namespace exo::cli
