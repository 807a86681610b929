#pragma once
// A session that ended elsewhere, stored as a whole: the target of `exobalance-cli import`
// (a bundle of `export --format json` from another database).

#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

#include "core/metrics/sample.h"
#include "core/session/session_event.h"
#include "database/database.h"
#include "database/records.h"

namespace exo {

/// Everything one session stores. `record.id` is ignored; `record.patient_id` and
/// `record.protocol_id` are ids in the target database (or unset).
struct SessionCopy {
  SessionRecord record;
  std::vector<std::pair<int64_t, Sample>> samples;  ///< (tick, sample) in tick order
  std::vector<SessionEvent> events;                 ///< in recording order
  std::vector<MetricValue> metrics;
};

/// Stores `copy` as a new session with its timestamps, status, parameters, samples, events and
/// metrics, and one audit row ("insert", `change`), inside the caller's transaction if there is
/// one (else in its own). Only a session that has ended (completed, fell, aborted, interrupted)
/// can be copied. Throws ValidationError (parameters, status, unknown patient or protocol, an
/// empty `who`) and DatabaseError; nothing is stored then. Returns the new session's id.
int64_t StoreSessionCopy(const Database& db, const SessionCopy& copy, std::string_view who,
                         std::string_view change);

}  // namespace exo
