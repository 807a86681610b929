// exobalance-lab: the research lab's command line (training, evaluation, the recognizer and
// corrector data). The commands and their options are in command_table.cpp; `exobalance-lab help`
// lists them. The clinic's commands are exobalance-cli's (main.cpp); both link exo_cli_commands.

#include "app/cli/command_table.h"
#include "app/cli/program.h"

int main(int argc, char** argv) { return exo::cli::RunProgram(exo::cli::Program::kLab, argc, argv); }
