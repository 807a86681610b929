#pragma once
// The append-only audit log: who changed which clinical record, when, and how. The table's
// triggers refuse UPDATE and DELETE, so rows can only be added.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "database/database.h"
#include "database/records.h"

namespace exo {

/// Current time as ISO-8601 UTC with milliseconds ("2026-12-13T19:33:35.123Z").
std::string UtcTimestamp();

/// Reads and appends audit rows. Same thread rules as the Database it uses.
class AuditLog {
 public:
  /// Works on `db`, which must outlive this object.
  explicit AuditLog(const Database& db) : db_(db) {}

  /// Appends one row stamped with the current time. Call it inside the transaction that makes
  /// the change, so both or neither are stored. Throws DatabaseError (ValidationError for an
  /// empty `who`).
  void Append(std::string_view who, std::string_view table_name, int64_t row_id,
              std::string_view action, std::string_view change) const;

  /// Rows in insertion order, optionally only those of one table / one row of it.
  std::vector<AuditEntry> List(std::optional<std::string_view> table_name = std::nullopt,
                               std::optional<int64_t> row_id = std::nullopt) const;

 private:
  const Database& db_;
};

}  // namespace exo
