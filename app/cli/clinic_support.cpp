#include "app/cli/clinic_support.h"

#include "ui/records/protocol_rows.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <cstdlib>
#include <filesystem>

#include "database/database_location.h"
#include "database/patient_repository.h"
#include "database/session_repository.h"
#include "database/validation.h"

namespace exo::cli {
namespace {

nlohmann::json OptionalJson(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json();
}

}  // namespace

std::unique_ptr<Database> OpenDatabase(const Args& args, bool may_create) {
  const std::optional<std::string> path = args.Optional("db");
  if (!path || path->empty()) throw UsageError("--db FILE is required");
  std::error_code ec;
  const bool exists = std::filesystem::exists(*path, ec);
  if (!exists && !may_create) {
    bool is_default = false;
    try {
      is_default = *path == DefaultDatabasePath();
    } catch (const DatabaseError&) {
    }
    throw UsageError((is_default ? "no --db FILE given, and the default database '"
                                 : "database file '") +
                     *path + "' does not exist (create it with 'patient add' or 'protocol import')");
  }
  if (exists && std::filesystem::is_directory(*path, ec)) {
    throw UsageError("database '" + *path + "' is a directory, not a file");
  }
  if (!exists && may_create) {
    try {
      if (*path == DefaultDatabasePath()) CreateDatabaseDirectory(*path);
    } catch (const DatabaseError& e) {
      throw UsageError(e.what());
    }
  }
  if (!exists) {
    const std::filesystem::path parent = std::filesystem::path(*path).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
      throw UsageError("cannot create database '" + *path + "': directory '" + parent.string() +
                       "' does not exist");
    }
  }
  try {
    return std::make_unique<Database>(*path);
  } catch (const DatabaseError& e) {
    throw UsageError(e.what());
  }
}

void CreateOwnerOnlyFile(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) throw UsageError("cannot write '" + path.string() + "': " + std::strerror(errno));
  const bool ok = ::fchmod(fd, 0600) == 0;  // an existing file keeps its mode otherwise
  ::close(fd);
  if (!ok) throw UsageError("cannot make '" + path.string() + "' owner-only: " + std::strerror(errno));
}

std::string Actor(const Args& args) {
  if (auto by = args.Optional("by")) {
    try {
      ValidateActor(*by);
    } catch (const ValidationError& e) {
      throw UsageError(std::string("--by: ") + e.what());
    }
    return *by;
  }
  const char* user = std::getenv("USER");
  if (user != nullptr && *user != '\0') return user;
  return "exobalance-cli";
}

Patient RequirePatient(const Database& db, const std::string& code) {
  auto p = PatientRepository(db).FindByCode(code);
  if (!p) {
    throw UsageError("no patient with code '" + code + "' in " + db.path() +
                     " (see 'patient list')");
  }
  return *p;
}

SessionRecord RequireSession(const Database& db, int64_t id) {
  auto s = SessionRepository(db).Find(id);
  if (!s) {
    throw UsageError("no session with id " + std::to_string(id) + " in " + db.path() +
                     " (see 'session list')");
  }
  return *s;
}

ProtocolRecord ToProtocolRecord(const Protocol& protocol, const std::string& json_text) {
  ProtocolRecord r;
  r.name = protocol.name;
  r.description = protocol.description;
  r.json = json_text;
  r.events = ui::eventRows(protocol);
  return r;
}

std::vector<int64_t> ParseIdList(const std::string& option, const std::string& text) {
  std::vector<int64_t> ids;
  auto parse = [&](const std::string& s) -> int64_t {
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || end == s.c_str() || *end != '\0' || errno != 0 || v <= 0) {
      throw UsageError("--" + option + " expects positive session ids like 1,2,5-7, got '" +
                       text + "'");
    }
    return v;
  };
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::size_t dash = item.find('-');
    if (dash != std::string::npos && dash > 0) {
      const int64_t a = parse(item.substr(0, dash)), b = parse(item.substr(dash + 1));
      if (b < a || b - a > 10000) {
        throw UsageError("--" + option + ": range '" + item + "' is empty or too long");
      }
      for (int64_t i = a; i <= b; ++i) ids.push_back(i);
    } else {
      ids.push_back(parse(item));
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  for (std::size_t i = 0; i < ids.size(); ++i) {
    for (std::size_t k = 0; k < i; ++k) {
      if (ids[i] == ids[k]) {
        throw UsageError("--" + option + ": session " + std::to_string(ids[i]) +
                         " is listed twice");
      }
    }
  }
  return ids;
}

nlohmann::json PatientJson(const Patient& p) {
  return {{"id", p.id},
          {"code", p.code},
          {"name", p.name},
          {"birth_year", p.birth_year},
          {"sex", std::string(SexName(p.sex))},
          {"height_m", p.height_m},
          {"weight_kg", p.weight_kg},
          {"thigh_length_m", OptionalJson(p.thigh_length_m)},
          {"shank_length_m", OptionalJson(p.shank_length_m)},
          {"diagnosis", p.diagnosis},
          {"affected_side", std::string(AffectedSideName(p.affected_side))},
          {"notes", p.notes},
          {"created_at", p.created_at},
          {"updated_at", p.updated_at}};
}

nlohmann::json ProtocolJson(const ProtocolRecord& p) {
  nlohmann::json events = nlohmann::json::array();
  for (const ProtocolEventRow& e : p.events) {
    events.push_back({{"kind", e.kind},
                      {"trigger_kind", e.trigger_kind},
                      {"trigger_value", e.trigger_value},
                      {"trigger_value_max", OptionalJson(e.trigger_value_max)},
                      {"trigger_cycle", e.trigger_cycle},
                      {"trigger_rising", e.trigger_rising},
                      {"trigger_joint", e.trigger_joint},
                      {"segment", e.segment},
                      {"magnitude_n", e.magnitude_n},
                      {"magnitude_max_n", OptionalJson(e.magnitude_max_n)},
                      {"direction", e.direction},
                      {"duration_s", e.duration_s}});
  }
  return {{"id", p.id},         {"name", p.name},           {"description", p.description},
          {"events", events},   {"created_at", p.created_at}, {"updated_at", p.updated_at}};
}

nlohmann::json SessionParamsJson(const SessionParams& p) {
  return {{"controller", p.controller},
          {"mode", std::string(SessionModeName(p.mode))},
          {"duration_s", OptionalJson(p.duration_s)},
          {"gait_cycles", p.gait_cycles ? nlohmann::json(*p.gait_cycles) : nlohmann::json()},
          {"walking_speed_mps", p.walking_speed_mps},
          {"body_weight_support_pct", p.body_weight_support_pct},
          {"friction", p.friction},
          {"f_max_hip_n", p.f_max_hip_n},
          {"f_max_knee_n", p.f_max_knee_n},
          {"f_min_n", p.f_min_n},
          {"safety_threshold_n", p.safety_threshold_n},
          {"seed", p.seed}};
}

nlohmann::json SessionRecordJson(const SessionRecord& s) {
  return {{"id", s.id},
          {"patient_id", s.patient_id ? nlohmann::json(*s.patient_id) : nlohmann::json()},
          {"protocol_id", s.protocol_id ? nlohmann::json(*s.protocol_id) : nlohmann::json()},
          {"status", std::string(SessionStatusName(s.status))},
          {"params", SessionParamsJson(s.params)},
          {"planned_at", s.planned_at},
          {"started_at", s.started_at},
          {"ended_at", s.ended_at},
          {"run_by", s.run_by},
          {"notes", s.notes},
          {"dropped_samples", s.dropped_samples},
          {"dropped_events", s.dropped_events}};
}

}  // namespace exo::cli
