#pragma once
// One stored session as the history, review and trial-report screens list it: the record, its
// metrics and how it ended, read from the database.

#include <QString>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "database/database.h"
#include "database/records.h"

namespace exo::ui {

/// How a session ended, as the clinician reads it. The database keeps completed / fell / aborted /
/// interrupted; for an aborted one the events tell an emergency stop, a fault or an operator stop
/// apart (and a fall, for a session stored before 'fell' existed).
enum class SessionEnd {
  kPlanned, kRunning, kCompleted, kStopped, kEmergencyStopped, kFallen, kFault, kAborted,
  kInterrupted
};

/// Translated text of `end` ("emergency stop", "fell", ...).
QString sessionEndText(SessionEnd end);

/// A stored session with what the lists show.
struct SessionSummary {
  SessionRecord record;
  QString patient_code;   ///< "" for a session without a patient
  QString protocol_name;  ///< "" for a session without perturbations
  std::vector<MetricValue> metrics;
  SessionEnd end = SessionEnd::kPlanned;

  /// The metric named `name`, if stored.
  std::optional<double> metric(std::string_view name) const;
};

/// Sessions of `patient_id` (all sessions when unset), oldest first, with metrics and end.
/// Same thread rules as the Database. Throws DatabaseError.
std::vector<SessionSummary> loadSessionSummaries(const Database& db,
                                                 std::optional<int64_t> patient_id = std::nullopt);
/// One session; throws DatabaseError when there is none.
SessionSummary loadSessionSummary(const Database& db, int64_t session_id);

}  // namespace exo::ui
