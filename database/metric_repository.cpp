#include "database/metric_repository.h"

#include <set>
#include <string>

namespace exo {

void MetricRepository::Store(int64_t session_id, const std::vector<MetricValue>& metrics) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    if (metrics[i].name.empty()) {
      throw ValidationError("name", "metric [" + std::to_string(i) + "] has no name");
    }
    if (!names.insert(metrics[i].name).second) {
      throw ValidationError("name", "metric '" + metrics[i].name + "' is given twice");
    }
  }
  Transaction tx(db_);
  Statement session = db_.Prepare("SELECT 1 FROM sessions WHERE id = ?");
  session.BindAll(session_id);
  if (!session.Step()) {
    throw DatabaseError("database " + db_.path() + ": no session with id " +
                        std::to_string(session_id) + " to store metrics for");
  }
  Statement upsert = db_.Prepare(
      "INSERT INTO metrics (session_id, name, value, unit) VALUES (?, ?, ?, ?) "
      "ON CONFLICT (session_id, name) DO UPDATE SET value = excluded.value, unit = excluded.unit");
  for (const MetricValue& m : metrics) {
    upsert.BindAll(session_id, m.name, m.value, m.unit);
    upsert.Run();
    upsert.Reset();
  }
  tx.Commit();
}

std::vector<MetricValue> MetricRepository::Read(int64_t session_id) const {
  Statement query =
      db_.Prepare("SELECT name, value, unit FROM metrics WHERE session_id = ? ORDER BY id");
  query.BindAll(session_id);
  std::vector<MetricValue> metrics;
  while (query.Step()) {
    metrics.push_back({query.Text(0), query.Double(1), query.Text(2)});
  }
  return metrics;
}

}  // namespace exo
