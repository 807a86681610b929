#pragma once
// Numbered schema migrations, applied in order when a database is opened (PRAGMA user_version
// holds the number of the last one applied). A migration, once released, is never edited: a
// schema change is a new migration appended at the end.

#include <span>
#include <string_view>

namespace exo {

/// One schema step: after it, PRAGMA user_version == version.
struct Migration {
  int version;                   ///< 1, 2, 3, ... without gaps
  std::string_view description;  ///< what it adds, for error messages
  std::string_view sql;          ///< executed inside one write transaction
};

/// All migrations, ascending by version.
std::span<const Migration> Migrations();

/// Highest schema version this build knows (the version of the last migration).
int LatestSchemaVersion();

}  // namespace exo
