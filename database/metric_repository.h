#pragma once
// Per-session metrics (ZMP proportions, tracking error, DTW, force response, ...).

#include <cstdint>
#include <vector>

#include "database/database.h"
#include "database/records.h"

namespace exo {

/// Stores and reads a session's metrics. Same thread rules as the Database.
class MetricRepository {
 public:
  /// Works on `db`, which must outlive this object.
  explicit MetricRepository(const Database& db) : db_(db) {}

  /// Stores `metrics` for the session in one transaction; a metric whose name is already
  /// stored for the session is replaced. A NaN value (undefined metric) is kept as NaN. Throws
  /// ValidationError (empty or duplicate name in `metrics`) and DatabaseError (unknown session).
  void Store(int64_t session_id, const std::vector<MetricValue>& metrics);
  /// The session's metrics in the order they were first stored.
  std::vector<MetricValue> Read(int64_t session_id) const;

 private:
  const Database& db_;
};

}  // namespace exo
