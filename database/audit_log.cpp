#include "database/audit_log.h"

#include <chrono>
#include <cstdio>
#include <ctime>

#include "database/validation.h"

namespace exo {

std::string UtcTimestamp() {
  const auto now = std::chrono::system_clock::now();
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch());
  const std::time_t seconds = static_cast<std::time_t>(ms.count() / 1000);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[64];
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", utc.tm_year + 1900,
                utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec,
                static_cast<int>(ms.count() % 1000));
  return text;
}

void AuditLog::Append(std::string_view who, std::string_view table_name, int64_t row_id,
                      std::string_view action, std::string_view change) const {
  ValidateActor(who);
  db_.Prepare(
         "INSERT INTO audit_log (at_utc, who, table_name, row_id, action, change) "
         "VALUES (?, ?, ?, ?, ?, ?)")
      .BindAll(UtcTimestamp(), who, table_name, row_id, action, change)
      .Run();
}

std::vector<AuditEntry> AuditLog::List(std::optional<std::string_view> table_name,
                                       std::optional<int64_t> row_id) const {
  Statement query = db_.Prepare(
      "SELECT id, at_utc, who, table_name, row_id, action, change FROM audit_log "
      "WHERE (?1 IS NULL OR table_name = ?1) AND (?2 IS NULL OR row_id = ?2) ORDER BY id");
  query.BindAll(table_name, row_id);
  std::vector<AuditEntry> rows;
  while (query.Step()) {
    rows.push_back({query.Int64(0), query.Text(1), query.Text(2), query.Text(3), query.Int64(4),
                    query.Text(5), query.Text(6)});
  }
  return rows;
}

}  // namespace exo
