#pragma once
// A session's recorded time series (one row per control tick) and its discrete events.

#include <cstdint>
#include <optional>
#include <vector>

#include "core/metrics/sample.h"
#include "core/session/session_event.h"
#include "database/database.h"

namespace exo {

/// Writes and reads samples and events. Writes are not audited (they are the record itself,
/// not edits of it) and open no transaction of their own: wrap a batch in a Transaction.
/// NaN fields are stored as NULL and read back as NaN. Same thread rules as the Database.
class SampleRepository {
 public:
  /// Works on `db`, which must outlive this object.
  explicit SampleRepository(const Database& db) : db_(db) {}

  /// Appends `sample` as tick `tick` (the control loop's sample number) of session
  /// `session_id`. Throws DatabaseError (unknown session, duplicate tick, I/O).
  void AppendSample(int64_t session_id, int64_t tick, const Sample& sample);
  /// Appends one event of session `session_id`. Throws DatabaseError.
  void AppendEvent(int64_t session_id, const SessionEvent& event);

  /// All samples of the session in tick order.
  std::vector<Sample> ReadSamples(int64_t session_id) const;
  /// Samples with t0_s <= time_s <= t1_s, in time order (uses the (session_id, time_s) index).
  std::vector<Sample> ReadSamplesBetween(int64_t session_id, double t0_s, double t1_s) const;
  /// Tick numbers of the stored samples, ascending; a gap is where samples were dropped.
  std::vector<int64_t> ReadTicks(int64_t session_id) const;
  /// Number of stored samples of the session.
  int64_t CountSamples(int64_t session_id) const;
  /// All events of the session in recording order. Throws DatabaseError on an unknown type.
  std::vector<SessionEvent> ReadEvents(int64_t session_id) const;

 private:
  std::vector<Sample> Read(const char* where_order, int64_t session_id, std::optional<double> t0,
                           std::optional<double> t1) const;

  const Database& db_;
  std::optional<Statement> insert_sample_;  // prepared once, reused by the recorder's batches
  std::optional<Statement> insert_event_;
};

}  // namespace exo
