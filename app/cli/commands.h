#pragma once
// Subcommands of exobalance-cli. Each returns the process exit code; UsageError -> 2.

#include <string>
#include <vector>

namespace exo::cli {

int Simulate(const std::vector<std::string>& args);
int Evaluate(const std::vector<std::string>& args);
int Train(const std::vector<std::string>& args);
int PlotTraining(const std::vector<std::string>& args);
int ReferenceDynamicsCommand(const std::vector<std::string>& args);
/// learned-gait: position control's trajectory from a BDMG's walk (app/cli/learned_gait_command.cpp).
int LearnedGait(const std::vector<std::string>& args);

}  // namespace exo::cli
