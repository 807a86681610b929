#pragma once
// First start: a demo patient and the paper's protocols, so that the application shows
// something to work with at once (issue: "First start").

#include <string>

#include "database/database.h"

namespace exo::gui {

/// What seeding did.
struct SeedReport {
  bool seeded = false;       ///< false: the database already held records; nothing changed
  int protocols_added = 0;
  std::string errors;        ///< protocol files that could not be read (named)
};

/// On a database without patients, protocols or sessions: registers the demo patient
/// "DEMO-001" and every protocol file of `protocols_dir` (resources/protocols). Audited as
/// `who`. Throws DatabaseError.
SeedReport seedDemoData(const Database& db, const std::string& protocols_dir, const std::string& who);

}  // namespace exo::gui
