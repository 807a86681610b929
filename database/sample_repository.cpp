#include "database/sample_repository.h"

#include <initializer_list>
#include <string>

namespace exo {

namespace {

constexpr const char* kSampleColumns =
    "time_s, phase, "
    "q_right_hip, q_left_hip, q_right_knee, q_left_knee, "
    "q_ref_right_hip, q_ref_left_hip, q_ref_right_knee, q_ref_left_knee, "
    "command_right_hip, command_left_hip, command_right_knee, command_left_knee, "
    "zmp_x, zmp_y, cop_x, cop_y, support_centre_x, support_centre_y, "
    "zmp_support_scale, zmp_margin_m, xcom_margin_m, support_points, pelvis_x_m, pelvis_z_m, "
    "force_x_n, force_y_n, force_z_n, force_n, force_leg, flags, cop_support_scale";
constexpr int kSampleColumnCount = 33;

EventType ParseEventType(const std::string& name, const std::string& file) {
  for (int i = 0; i <= static_cast<int>(EventType::kInfo); ++i) {
    const auto type = static_cast<EventType>(i);
    if (EventTypeName(type) == name) {
      return type;
    }
  }
  throw DatabaseError("database " + file + ": unknown event type '" + name + "'");
}

}  // namespace

void SampleRepository::AppendSample(int64_t session_id, int64_t tick, const Sample& s) {
  if (!insert_sample_) {
    std::string sql =
        "INSERT INTO samples (session_id, tick, " + std::string(kSampleColumns) + ") VALUES (?, ?";
    for (int i = 0; i < kSampleColumnCount; ++i) {
      sql += ", ?";
    }
    sql += ")";
    insert_sample_.emplace(db_.Prepare(sql));
  }
  Statement& insert = *insert_sample_;
  insert.Reset();
  int i = 1;
  auto bind = [&insert, &i](const auto& value) { insert.Bind(i++, value); };
  bind(session_id);
  bind(tick);
  bind(s.time_s);
  bind(s.phase);
  for (double v : s.q) {
    bind(v);
  }
  for (double v : s.q_ref) {
    bind(v);
  }
  for (double v : s.command) {
    bind(v);
  }
  for (const auto* pair : {&s.zmp, &s.cop, &s.support_centre}) {
    bind((*pair)[0]);
    bind((*pair)[1]);
  }
  bind(s.zmp_support_scale);
  bind(s.zmp_margin_m);
  bind(s.xcom_margin_m);
  bind(s.support_points);
  bind(s.pelvis_x_m);
  bind(s.pelvis_z_m);
  for (double v : s.force) {
    bind(v);
  }
  bind(s.force_n);
  bind(static_cast<int>(s.force_leg));
  bind(s.flags);
  bind(s.cop_support_scale);
  insert.Run();
}

void SampleRepository::AppendEvent(int64_t session_id, const SessionEvent& e) {
  if (!insert_event_) {
    insert_event_.emplace(
        db_.Prepare("INSERT INTO events (session_id, time_s, type, code, value, message) "
                    "VALUES (?, ?, ?, ?, ?, ?)"));
  }
  Statement& insert = *insert_event_;
  insert.Reset();
  insert.BindAll(session_id, e.time_s, EventTypeName(e.type), e.code, e.value, e.Message());
  insert.Run();
}

std::vector<Sample> SampleRepository::Read(const char* where_order, int64_t session_id,
                                           std::optional<double> t0,
                                           std::optional<double> t1) const {
  Statement query = db_.Prepare("SELECT " + std::string(kSampleColumns) +
                                " FROM samples WHERE session_id = ? " + where_order);
  query.Bind(1, session_id);
  if (t0 && t1) {
    query.Bind(2, *t0).Bind(3, *t1);
  }
  std::vector<Sample> samples;
  while (query.Step()) {
    Sample s;
    int c = 0;
    s.time_s = query.Double(c++);
    s.phase = query.Double(c++);
    for (double& v : s.q) {
      v = query.Double(c++);
    }
    for (double& v : s.q_ref) {
      v = query.Double(c++);
    }
    for (double& v : s.command) {
      v = query.Double(c++);
    }
    s.zmp = {query.Double(c), query.Double(c + 1)};
    c += 2;
    s.cop = {query.Double(c), query.Double(c + 1)};
    c += 2;
    s.support_centre = {query.Double(c), query.Double(c + 1)};
    c += 2;
    s.zmp_support_scale = query.Double(c++);
    s.zmp_margin_m = query.Double(c++);
    s.xcom_margin_m = query.Double(c++);
    s.support_points = static_cast<int>(query.Int64(c++));
    s.pelvis_x_m = query.Double(c++);
    s.pelvis_z_m = query.Double(c++);
    s.force = {query.Double(c), query.Double(c + 1), query.Double(c + 2)};
    c += 3;
    s.force_n = query.Double(c++);
    s.force_leg = static_cast<ForceLeg>(query.Int64(c++));
    s.flags = static_cast<uint32_t>(query.Int64(c++));
    s.cop_support_scale = query.Double(c++);  // NULL (before schema 4) reads as NaN
    samples.push_back(s);
  }
  return samples;
}

std::vector<Sample> SampleRepository::ReadSamples(int64_t session_id) const {
  return Read("ORDER BY tick", session_id, std::nullopt, std::nullopt);
}

std::vector<Sample> SampleRepository::ReadSamplesBetween(int64_t session_id, double t0_s,
                                                         double t1_s) const {
  return Read("AND time_s BETWEEN ? AND ? ORDER BY time_s, tick", session_id, t0_s, t1_s);
}

std::vector<int64_t> SampleRepository::ReadTicks(int64_t session_id) const {
  Statement query = db_.Prepare("SELECT tick FROM samples WHERE session_id = ? ORDER BY tick");
  query.BindAll(session_id);
  std::vector<int64_t> ticks;
  while (query.Step()) {
    ticks.push_back(query.Int64(0));
  }
  return ticks;
}

int64_t SampleRepository::CountSamples(int64_t session_id) const {
  Statement query = db_.Prepare("SELECT count(*) FROM samples WHERE session_id = ?");
  query.BindAll(session_id);
  query.Step();
  return query.Int64(0);
}

std::vector<SessionEvent> SampleRepository::ReadEvents(int64_t session_id) const {
  Statement query = db_.Prepare(
      "SELECT time_s, type, code, value, message FROM events WHERE session_id = ? ORDER BY id");
  query.BindAll(session_id);
  std::vector<SessionEvent> events;
  while (query.Step()) {
    events.push_back(SessionEvent::Make(query.Double(0), ParseEventType(query.Text(1), db_.path()),
                                        query.Text(4), static_cast<int32_t>(query.Int64(2)),
                                        query.Double(3)));
  }
  return events;
}

}  // namespace exo
