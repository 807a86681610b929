#include "app/cli/cli_args.h"
#include "app/cli/commands.h"
namespace exo::cli {
int Train(const std::vector<std::string>&) { throw UsageError("train: not built yet"); }
}  // namespace exo::cli
