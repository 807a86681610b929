#pragma once
// Perturbation protocols: the JSON text (format owned by core/sim) stored verbatim, with its
// parsed events in perturbation_events and their count as a summary.

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "database/database.h"
#include "database/records.h"

namespace exo {

/// Reads and writes protocols. Changes are validated (ValidationError, nothing written) and
/// audited in the same transaction. A protocol used by a session that has started is part of
/// that clinical record and can no longer be changed or deleted: store a new one instead.
/// Same thread rules as the Database.
class ProtocolRepository {
 public:
  /// Works on `db`, which must outlive this object.
  explicit ProtocolRepository(const Database& db) : db_(db) {}

  /// Stores `protocol` with its events and returns the new id. Throws ValidationError (invalid
  /// field or event, name already in use, case-insensitive) and DatabaseError.
  int64_t Add(const ProtocolRecord& protocol, std::string_view who);
  /// Replaces the protocol protocol.id (name, description, JSON, events). Returns false,
  /// writing nothing, when nothing changed. Throws ValidationError, and DatabaseError when it
  /// does not exist or a started session uses it.
  bool Update(const ProtocolRecord& protocol, std::string_view who);
  /// Deletes a protocol no session uses. Throws DatabaseError otherwise.
  void Remove(int64_t id, std::string_view who);

  /// The protocol with `id` and its events, if any.
  std::optional<ProtocolRecord> Find(int64_t id) const;
  /// The protocol named `name` (case-insensitive), if any.
  std::optional<ProtocolRecord> FindByName(std::string_view name) const;
  /// Throws DatabaseError when there is no protocol `id`.
  ProtocolRecord Get(int64_t id) const;
  /// All protocols with their events, ordered by name.
  std::vector<ProtocolRecord> List() const;
  /// The stored summary count of events of protocol `id` (protocols.event_count).
  int64_t EventCount(int64_t id) const;

 private:
  void CheckNameFree(const ProtocolRecord& protocol) const;
  void InsertEvents(int64_t protocol_id, const std::vector<ProtocolEventRow>& events) const;
  std::vector<ProtocolEventRow> ReadEvents(int64_t protocol_id) const;
  std::vector<ProtocolRecord> Query(std::string_view where, std::optional<int64_t> id,
                                    std::optional<std::string_view> name) const;

  const Database& db_;
};

}  // namespace exo
