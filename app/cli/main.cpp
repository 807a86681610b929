// exobalance-cli: the clinic's command line (patients, protocols, sessions, reports, exports).
// The commands and their options are in command_table.cpp; `exobalance-cli help` lists them.

#include "app/cli/command_table.h"
#include "app/cli/program.h"

int main(int argc, char** argv) { return exo::cli::RunProgram(exo::cli::Program::kClinic, argc, argv); }
