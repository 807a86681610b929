#include "app/cli/cli_args.h"
#include "app/cli/commands.h"
namespace exo::cli {
int Evaluate(const std::vector<std::string>&) { throw UsageError("evaluate: not built yet"); }
}  // namespace exo::cli
