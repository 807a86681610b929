#pragma once
// Reads the trials of a report from the database (sessions, their samples and fall events).

#include <cstdint>
#include <vector>

#include "database/database.h"
#include "ui/report/trial_comparison.h"

namespace exo::report {

/// The sessions `ids` as trials, in that order, with their samples, controller, protocol name,
/// patient code, status and whether a fall was recorded. Throws std::invalid_argument naming
/// the id when a session does not exist or has no samples (never ran), DatabaseError on I/O.
/// Same thread rules as the Database.
std::vector<TrialInput> loadTrials(const Database& db, const std::vector<int64_t>& ids);

}  // namespace exo::report
