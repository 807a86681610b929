#include "database/protocol_repository.h"

#include <string>

#include "database/audit_log.h"
#include "database/validation.h"

namespace exo {

void ProtocolRepository::CheckNameFree(const ProtocolRecord& protocol) const {
  Statement query = db_.Prepare("SELECT id FROM protocols WHERE name = ? AND id <> ?");
  query.BindAll(protocol.name, protocol.id);
  if (query.Step()) {
    throw ValidationError("name", "protocol name '" + protocol.name +
                                      "' is already used by another protocol (id " +
                                      std::to_string(query.Int64(0)) + ")");
  }
}

void ProtocolRepository::InsertEvents(int64_t protocol_id,
                                      const std::vector<ProtocolEventRow>& events) const {
  Statement insert = db_.Prepare(
      "INSERT INTO perturbation_events (protocol_id, ordinal, kind, trigger_kind, trigger_value, "
      "trigger_value_max, trigger_cycle, trigger_rising, trigger_joint, segment, magnitude_n, "
      "magnitude_max_n, direction_x, direction_y, direction_z, duration_s) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  for (std::size_t i = 0; i < events.size(); ++i) {
    const ProtocolEventRow& e = events[i];
    insert.BindAll(protocol_id, i, e.kind, e.trigger_kind, e.trigger_value, e.trigger_value_max,
                   e.trigger_cycle, e.trigger_rising, e.trigger_joint, e.segment, e.magnitude_n,
                   e.magnitude_max_n, e.direction[0], e.direction[1], e.direction[2], e.duration_s);
    insert.Run();
    insert.Reset();
  }
}

int64_t ProtocolRepository::Add(const ProtocolRecord& protocol, std::string_view who) {
  ValidateActor(who);
  ValidateProtocol(protocol);
  Transaction tx(db_);
  ProtocolRecord p = protocol;
  p.id = 0;
  CheckNameFree(p);
  const std::string now = UtcTimestamp();
  db_.Prepare(
         "INSERT INTO protocols (name, description, json, event_count, created_at, updated_at) "
         "VALUES (?, ?, ?, ?, ?, ?)")
      .BindAll(p.name, p.description, p.json, p.events.size(), now, now)
      .Run();
  const int64_t id = db_.LastInsertRowId();
  InsertEvents(id, p.events);
  AuditLog(db_).Append(
      who, "protocols", id, "insert",
      "created protocol '" + p.name + "' (" + std::to_string(p.events.size()) + " events)");
  tx.Commit();
  return id;
}

bool ProtocolRepository::Update(const ProtocolRecord& protocol, std::string_view who) {
  ValidateActor(who);
  ValidateProtocol(protocol);
  Transaction tx(db_);
  const ProtocolRecord old = Get(protocol.id);
  std::string diff;
  auto add = [&diff](const std::string& item) { diff += (diff.empty() ? "" : "; ") + item; };
  if (old.name != protocol.name) {
    add("name '" + old.name + "' -> '" + protocol.name + "'");
  }
  if (old.description != protocol.description) {
    add("description changed");
  }
  if (old.json != protocol.json) {
    add("json changed");
  }
  if (old.events != protocol.events) {
    add("events changed (" + std::to_string(old.events.size()) + " -> " +
        std::to_string(protocol.events.size()) + ")");
  }
  if (diff.empty()) {
    return false;
  }
  Statement used =
      db_.Prepare("SELECT count(*) FROM sessions WHERE protocol_id = ? AND status <> 'planned'");
  used.BindAll(protocol.id);
  used.Step();
  if (const int64_t n = used.Int64(0); n > 0) {
    throw DatabaseError("protocol '" + old.name + "' was used by " + std::to_string(n) +
                        " session(s) that started; it cannot be changed, store a new protocol");
  }
  CheckNameFree(protocol);
  db_.Prepare(
         "UPDATE protocols SET name = ?, description = ?, json = ?, event_count = ?, "
         "updated_at = ? WHERE id = ?")
      .BindAll(protocol.name, protocol.description, protocol.json, protocol.events.size(),
               UtcTimestamp(), protocol.id)
      .Run();
  db_.Prepare("DELETE FROM perturbation_events WHERE protocol_id = ?").BindAll(protocol.id).Run();
  InsertEvents(protocol.id, protocol.events);
  AuditLog(db_).Append(who, "protocols", protocol.id, "update",
                       "protocol '" + old.name + "': " + diff);
  tx.Commit();
  return true;
}

void ProtocolRepository::Remove(int64_t id, std::string_view who) {
  ValidateActor(who);
  Transaction tx(db_);
  const ProtocolRecord old = Get(id);
  Statement used = db_.Prepare("SELECT count(*) FROM sessions WHERE protocol_id = ?");
  used.BindAll(id);
  used.Step();
  if (const int64_t n = used.Int64(0); n > 0) {
    throw DatabaseError("protocol '" + old.name + "' is used by " + std::to_string(n) +
                        " session(s); it cannot be deleted");
  }
  db_.Prepare("DELETE FROM protocols WHERE id = ?").BindAll(id).Run();
  AuditLog(db_).Append(who, "protocols", id, "delete", "deleted protocol '" + old.name + "'");
  tx.Commit();
}

std::vector<ProtocolEventRow> ProtocolRepository::ReadEvents(int64_t protocol_id) const {
  Statement query = db_.Prepare(
      "SELECT kind, trigger_kind, trigger_value, trigger_value_max, trigger_cycle, "
      "trigger_rising, trigger_joint, segment, magnitude_n, magnitude_max_n, direction_x, "
      "direction_y, direction_z, duration_s FROM perturbation_events WHERE protocol_id = ? "
      "ORDER BY ordinal");
  query.BindAll(protocol_id);
  std::vector<ProtocolEventRow> events;
  while (query.Step()) {
    ProtocolEventRow e;
    e.kind = query.Text(0);
    e.trigger_kind = query.Text(1);
    e.trigger_value = query.Double(2);
    e.trigger_value_max = query.OptionalDouble(3);
    e.trigger_cycle = static_cast<int>(query.Int64(4));
    e.trigger_rising = query.Int64(5) != 0;
    e.trigger_joint = query.Text(6);
    e.segment = query.Text(7);
    e.magnitude_n = query.Double(8);
    e.magnitude_max_n = query.OptionalDouble(9);
    e.direction = {query.Double(10), query.Double(11), query.Double(12)};
    e.duration_s = query.Double(13);
    events.push_back(e);
  }
  return events;
}

std::vector<ProtocolRecord> ProtocolRepository::Query(std::string_view where,
                                                      std::optional<int64_t> id,
                                                      std::optional<std::string_view> name) const {
  Statement query =
      db_.Prepare("SELECT id, name, description, json, created_at, updated_at FROM protocols " +
                  std::string(where) + " ORDER BY name");
  if (id) {
    query.Bind(1, *id);
  } else if (name) {
    query.Bind(1, *name);
  }
  std::vector<ProtocolRecord> protocols;
  while (query.Step()) {
    ProtocolRecord p;
    p.id = query.Int64(0);
    p.name = query.Text(1);
    p.description = query.Text(2);
    p.json = query.Text(3);
    p.created_at = query.Text(4);
    p.updated_at = query.Text(5);
    protocols.push_back(std::move(p));
  }
  for (ProtocolRecord& p : protocols) {
    p.events = ReadEvents(p.id);
  }
  return protocols;
}

std::optional<ProtocolRecord> ProtocolRepository::Find(int64_t id) const {
  std::vector<ProtocolRecord> found = Query("WHERE id = ?", id, std::nullopt);
  if (found.empty()) {
    return std::nullopt;
  }
  return found.front();
}

std::optional<ProtocolRecord> ProtocolRepository::FindByName(std::string_view name) const {
  std::vector<ProtocolRecord> found = Query("WHERE name = ?", std::nullopt, name);
  if (found.empty()) {
    return std::nullopt;
  }
  return found.front();
}

ProtocolRecord ProtocolRepository::Get(int64_t id) const {
  std::optional<ProtocolRecord> protocol = Find(id);
  if (!protocol) {
    throw DatabaseError("database " + db_.path() + ": no protocol with id " + std::to_string(id));
  }
  return *protocol;
}

std::vector<ProtocolRecord> ProtocolRepository::List() const {
  return Query("", std::nullopt, std::nullopt);
}

int64_t ProtocolRepository::EventCount(int64_t id) const {
  Statement query = db_.Prepare("SELECT event_count FROM protocols WHERE id = ?");
  query.BindAll(id);
  if (!query.Step()) {
    throw DatabaseError("database " + db_.path() + ": no protocol with id " + std::to_string(id));
  }
  return query.Int64(0);
}

}  // namespace exo
