// exobalance-cli import BUNDLE.json [--by WHO] [--db FILE] [--json]
//
// Puts a session bundle of `export --format json` (session_bundle.h) into this database as a
// new session, with its timestamps, status, parameters, samples, events and metrics; `export`
// of it gives the same bundle except for the ids. The patient is found by its code; when the
// database lacks it, an --identified bundle registers it, a pseudonymised one is refused. The
// protocol is found by name (it must then be the same protocol) or stored from the bundle.
// The whole bundle is read and checked before the database is opened, and stored in one
// transaction: a malformed bundle, one of a newer version, an unknown patient or a conflicting
// protocol exits with code 2 and writes nothing.

#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <numbers>
#include <sstream>

#include "app/cli/clinic_commands.h"
#include "app/cli/clinic_support.h"
#include "app/cli/command_table.h"
#include "app/cli/session_bundle.h"
#include "database/patient_repository.h"
#include "database/protocol_repository.h"
#include "database/session_import.h"
#include "database/validation.h"

namespace exo::cli {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Bundle {
  SessionCopy copy;
  int64_t source_id = 0;
  std::string patient_code;
  std::optional<Patient> patient;  ///< set when the bundle is identified (name, birth year)
  std::string protocol_name;
  std::optional<ProtocolRecord> protocol;  ///< set when the bundle carries the protocol's JSON
};

double NumberOrNaN(const nlohmann::json& v) { return v.is_null() ? kNaN : v.get<double>(); }

std::optional<double> OptionalNumber(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || j.at(key).is_null()) return std::nullopt;
  return j.at(key).get<double>();
}

EventType ParseEventTypeName(const std::string& name) {
  for (int i = 0; i <= static_cast<int>(EventType::kInfo); ++i) {
    if (EventTypeName(static_cast<EventType>(i)) == name) return static_cast<EventType>(i);
  }
  throw std::invalid_argument("unknown event type '" + name + "'");
}

SessionParams ParseParams(const nlohmann::json& p) {
  SessionParams s;
  s.controller = p.at("controller").get<std::string>();
  s.mode = ParseSessionMode(p.at("mode").get<std::string>());
  s.duration_s = OptionalNumber(p, "duration_s");
  if (!p.at("gait_cycles").is_null()) s.gait_cycles = p.at("gait_cycles").get<int>();
  s.walking_speed_mps = p.at("walking_speed_mps").get<double>();
  s.body_weight_support_pct = p.at("body_weight_support_pct").get<double>();
  s.friction = p.at("friction").get<double>();
  s.f_max_hip_n = p.at("f_max_hip_n").get<double>();
  s.f_max_knee_n = p.at("f_max_knee_n").get<double>();
  s.f_min_n = p.at("f_min_n").get<double>();
  s.safety_threshold_n = p.at("safety_threshold_n").get<double>();
  s.seed = p.at("seed").get<uint64_t>();
  return s;
}

Patient ParsePatient(const nlohmann::json& p) {
  Patient r;
  r.code = p.at("code").get<std::string>();
  r.name = p.at("name").get<std::string>();
  r.birth_year = p.at("birth_year").get<int>();
  r.sex = ParseSex(p.at("sex").get<std::string>());
  r.height_m = p.at("height_m").get<double>();
  r.weight_kg = p.at("weight_kg").get<double>();
  r.thigh_length_m = OptionalNumber(p, "thigh_length_m");
  r.shank_length_m = OptionalNumber(p, "shank_length_m");
  r.diagnosis = p.at("diagnosis").get<std::string>();
  r.affected_side = ParseAffectedSide(p.at("affected_side").get<std::string>());
  r.notes = p.value("notes", std::string());
  return r;
}

// the version of a "format" string; 0 when it is not a session bundle's
int BundleVersion(const std::string& format) {
  if (format.rfind(kBundleFormatPrefix, 0) != 0) return 0;
  const std::string number = format.substr(kBundleFormatPrefix.size());
  if (number.empty() || number.find_first_not_of("0123456789") != std::string::npos ||
      number.size() > 6) {
    return 0;
  }
  return std::stoi(number);
}

Bundle ParseBundle(const nlohmann::json& j) {
  Bundle b;
  const nlohmann::json& session = j.at("session");
  SessionRecord& r = b.copy.record;
  b.source_id = session.at("id").get<int64_t>();
  r.status = ParseSessionStatus(session.at("status").get<std::string>());
  r.params = ParseParams(session.at("params"));
  r.planned_at = session.at("planned_at").get<std::string>();
  r.started_at = session.at("started_at").get<std::string>();
  r.ended_at = session.at("ended_at").get<std::string>();
  r.run_by = session.at("run_by").get<std::string>();
  r.notes = session.at("notes").get<std::string>();
  r.dropped_samples = session.at("dropped_samples").get<int64_t>();
  r.dropped_events = session.at("dropped_events").get<int64_t>();

  const nlohmann::json& params = j.at("params");
  const std::string angle_unit = params.at("angle_unit").at("value").get<std::string>();
  if (angle_unit != "rad" && angle_unit != "deg") {
    throw std::invalid_argument("params.angle_unit is '" + angle_unit + "', not rad or deg");
  }
  const bool degrees = angle_unit == "deg";
  b.patient_code = params.at("patient_code").at("value").get<std::string>();
  b.protocol_name = params.at("protocol_name").at("value").get<std::string>();

  // samples: every column of this build's table, each as long as sample_count
  const std::size_t n = j.at("sample_count").get<std::size_t>();
  const nlohmann::json& columns = j.at("samples");
  std::vector<Sample> samples(n);
  for (const SampleColumn& c : SampleColumns(degrees)) {
    const nlohmann::json& values = columns.at(c.name);
    if (!values.is_array() || values.size() != n) {
      throw std::invalid_argument("samples." + c.name + " does not hold sample_count = " +
                                  std::to_string(n) + " values");
    }
    for (std::size_t i = 0; i < n; ++i) c.read(samples[i], values[i]);
  }
  if (j.contains("flags")) {  // every bit, also those without a column
    const nlohmann::json& flags = j.at("flags");
    if (flags.size() != n) throw std::invalid_argument("flags does not hold sample_count values");
    for (std::size_t i = 0; i < n; ++i) samples[i].flags = flags[i].get<uint32_t>();
  }
  std::vector<int64_t> ticks(n);
  for (std::size_t i = 0; i < n; ++i) ticks[i] = static_cast<int64_t>(i);
  if (j.contains("ticks")) {
    ticks = j.at("ticks").get<std::vector<int64_t>>();
    if (ticks.size() != n) throw std::invalid_argument("ticks does not hold sample_count values");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && ticks[i] <= ticks[i - 1]) throw std::invalid_argument("ticks are not increasing");
    b.copy.samples.emplace_back(ticks[i], samples[i]);
  }
  for (const nlohmann::json& e : j.at("events")) {
    b.copy.events.push_back(SessionEvent::Make(
        NumberOrNaN(e.at("time_s")), ParseEventTypeName(e.at("type").get<std::string>()),
        e.at("message").get<std::string>(), e.at("code").get<int32_t>(), NumberOrNaN(e.at("value"))));
  }
  for (const nlohmann::json& m : j.at("metrics")) {
    MetricValue v{m.at("name").get<std::string>(), NumberOrNaN(m.at("value")),
                  m.at("unit").get<std::string>()};
    if (degrees && v.unit == "deg") {  // export --degrees turned rad-valued metrics into degrees
      v.value *= std::numbers::pi / 180.0;
      v.unit = "rad";
    }
    b.copy.metrics.push_back(v);
  }
  if (j.contains("patient") && !j.at("patient").is_null()) {
    const nlohmann::json& p = j.at("patient");
    b.patient_code = p.at("code").get<std::string>();
    if (p.contains("name") && p.contains("birth_year")) b.patient = ParsePatient(p);
  }
  if (j.contains("protocol") && !j.at("protocol").is_null()) {
    const nlohmann::json& p = j.at("protocol");
    const std::string text = p.at("json").get<std::string>();
    const Protocol parsed = Protocol::FromJson(text, "the bundle's protocol");
    b.protocol = ToProtocolRecord(parsed, text);
    b.protocol->description = p.at("description").get<std::string>();
    b.protocol_name = b.protocol->name;
  }
  return b;
}

Bundle ReadBundle(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw UsageError("cannot read bundle '" + file + "'");
  std::ostringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {
    throw UsageError("bundle " + file + " is not JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("format") || !j.at("format").is_string()) {
    throw UsageError("bundle " + file + " has no \"format\": not a session export");
  }
  const std::string format = j.at("format").get<std::string>();
  const int version = BundleVersion(format);
  if (version == 0) throw UsageError("bundle " + file + ": unknown format '" + format + "'");
  if (version > kBundleVersion) {
    throw UsageError("bundle " + file + " is of version " + std::to_string(version) +
                     " (" + format + "), newer than this build reads (" +
                     std::to_string(kBundleVersion) + ")");
  }
  try {
    Bundle b = ParseBundle(j);
    ValidateSessionParams(b.copy.record.params);
    if (b.patient) ValidatePatient(*b.patient);
    if (b.protocol) ValidateProtocol(*b.protocol);
    return b;
  } catch (const nlohmann::json::exception& e) {
    throw UsageError("bundle " + file + " is malformed: " + e.what());
  } catch (const std::exception& e) {  // std::invalid_argument, DatabaseError, ValidationError
    throw UsageError("bundle " + file + " is malformed: " + e.what());
  }
}

}  // namespace

int ImportCommand(const std::vector<std::string>& argv) {
  const Args args(argv, *FindCommandSpec("import", ""));
  const std::string file = args.Positionals().at(0);
  const std::string who = Actor(args);
  Bundle bundle = ReadBundle(file);  // everything checked before the database is opened
  auto db = OpenDatabase(args, /*may_create=*/false);
  Transaction tx(*db);
  bool patient_added = false, protocol_added = false;
  SessionRecord& record = bundle.copy.record;
  try {
    if (!bundle.patient_code.empty()) {
      if (auto p = PatientRepository(*db).FindByCode(bundle.patient_code)) {
        record.patient_id = p->id;
      } else if (bundle.patient) {
        record.patient_id = PatientRepository(*db).Add(*bundle.patient, who);
        patient_added = true;
      } else {
        throw UsageError("no patient with code '" + bundle.patient_code + "' in " + db->path() +
                         ": register it ('patient add --code " + bundle.patient_code +
                         " ...') or import an 'export --identified' bundle");
      }
    }
    if (!bundle.protocol_name.empty()) {
      ProtocolRepository protocols(*db);
      if (auto stored = protocols.FindByName(bundle.protocol_name)) {
        bool same = bundle.protocol && stored->json == bundle.protocol->json;
        if (!same && bundle.protocol) {
          try {
            same = Protocol::FromJson(stored->json).ToJson() ==
                   Protocol::FromJson(bundle.protocol->json).ToJson();
          } catch (const std::invalid_argument&) {
            same = false;
          }
        }
        if (!same && bundle.protocol) {
          throw UsageError("bundle " + file + ": " + db->path() + " holds a different protocol named '" +
                           bundle.protocol_name + "'");
        }
        record.protocol_id = stored->id;
      } else if (bundle.protocol) {
        record.protocol_id = protocols.Add(*bundle.protocol, who);
        protocol_added = true;
      } else {
        throw UsageError("bundle " + file + " names protocol '" + bundle.protocol_name +
                         "' without its JSON, and " + db->path() + " has none of that name");
      }
    }
    const int64_t id = StoreSessionCopy(*db, bundle.copy, who,
                                        "imported session " + std::to_string(bundle.source_id) +
                                            " of bundle " + file);
    tx.Commit();
    if (args.Flag("json")) {
      nlohmann::json j;
      j["session_id"] = id;
      j["source_session_id"] = bundle.source_id;
      j["patient"] = bundle.patient_code.empty() ? nlohmann::json() : nlohmann::json(bundle.patient_code);
      j["patient_added"] = patient_added;
      j["protocol"] = bundle.protocol_name.empty() ? nlohmann::json() : nlohmann::json(bundle.protocol_name);
      j["protocol_added"] = protocol_added;
      j["samples"] = bundle.copy.samples.size();
      j["events"] = bundle.copy.events.size();
      j["metrics"] = bundle.copy.metrics.size();
      std::cout << j.dump() << "\n";
    } else {
      std::cout << "session " << bundle.source_id << " of " << file << " imported as session " << id
                << " into " << db->path() << ": " << bundle.copy.samples.size() << " samples, "
                << bundle.copy.events.size() << " events, " << bundle.copy.metrics.size()
                << " metrics" << (patient_added ? ", patient registered" : "")
                << (protocol_added ? ", protocol stored" : "") << "\n";
    }
  } catch (const ValidationError& e) {
    throw UsageError("bundle " + file + ": " + e.what());
  }
  return 0;
}

}  // namespace exo::cli
