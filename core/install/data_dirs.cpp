#include "core/install/data_dirs.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace exo {
namespace {

// <exe dir>/../share/exobalance/<name> if it is a folder, else the build tree's `fallback`
std::string Find(const char* variable, const char* name, const char* fallback) {
  if (const char* v = std::getenv(variable); v != nullptr && *v != '\0') return v;
  const std::string exe = ExecutableDir();
  if (!exe.empty()) {
    std::error_code ec;
    const std::filesystem::path installed =
        std::filesystem::path(exe).parent_path() / "share" / "exobalance" / name;
    if (std::filesystem::is_directory(installed, ec)) {
      return std::filesystem::weakly_canonical(installed, ec).string();
    }
  }
  return fallback;
}

}  // namespace

std::string ExecutableDir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

std::string ResourceDir() {
  return Find("EXO_RESOURCE_DIR", "resources", EXO_SOURCE_RESOURCE_DIR);
}

std::string ModelsDir() { return Find("EXO_MODELS_DIR", "models", EXO_SOURCE_MODELS_DIR); }

}  // namespace exo
