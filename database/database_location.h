#pragma once
// Where the clinic database lives when no file is named: the user's data directory (XDG base
// directories), the same file the GUI opens (ui/settings UiSettings::defaultDatabaseFile, Qt's
// GenericDataLocation) and scripts/run.sh uses.

#include <string>

namespace exo {

/// $XDG_DATA_HOME/exobalance/exobalance.db when XDG_DATA_HOME is set to an absolute path, else
/// $HOME/.local/share/exobalance/exobalance.db. Throws DatabaseError when neither variable is
/// usable. Reads the environment: any thread, as long as nobody changes it meanwhile.
std::string DefaultDatabasePath();

/// Creates the directories of `database_path` that are missing, owner-only (0700) as the XDG
/// specification asks for its data directory. Throws DatabaseError naming the directory.
void CreateDatabaseDirectory(const std::string& database_path);

/// Creates `path` as an empty file readable and writable by its owner only (0600) when it does
/// not exist, so that SQLite (which gives its -wal and -shm files the database file's mode)
/// never creates a clinical record readable by others. An existing file is left as it is.
/// Throws DatabaseError naming the file when it cannot be created.
void CreateOwnerOnlyIfMissing(const std::string& path);

}  // namespace exo
