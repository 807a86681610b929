#include "database/database_location.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "database/database_error.h"

namespace exo {

std::string DefaultDatabasePath() {
  namespace fs = std::filesystem;
  const char* xdg = std::getenv("XDG_DATA_HOME");
  fs::path base;
  if (xdg != nullptr && *xdg != '\0' && fs::path(xdg).is_absolute()) {
    base = xdg;
  } else {
    const char* home = std::getenv("HOME");
    if (home == nullptr || *home == '\0') {
      throw DatabaseError("no database file given and neither XDG_DATA_HOME nor HOME is set");
    }
    base = fs::path(home) / ".local" / "share";
  }
  return (base / "exobalance" / "exobalance.db").string();
}

void CreateDatabaseDirectory(const std::string& database_path) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(database_path).parent_path();
  if (dir.empty()) return;
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return;
  // create each missing level, owner-only
  fs::path level;
  for (const fs::path& part : dir) {
    level /= part;
    if (fs::is_directory(level, ec)) continue;
    if (!fs::create_directory(level, ec) && !fs::is_directory(level)) {
      throw DatabaseError("cannot create the directory '" + level.string() + "': " + ec.message());
    }
    fs::permissions(level, fs::perms::owner_all, fs::perm_options::replace, ec);
  }
}

void CreateOwnerOnlyIfMissing(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd >= 0) {
    ::close(fd);
    return;
  }
  if (errno == EEXIST) return;
  throw DatabaseError("cannot create the database file '" + path + "': " + std::strerror(errno));
}

}  // namespace exo
