// exobalance-cli export --session N --format csv|json|mot --out FILE [--degrees] [--identified]
//     [--by WHO] [--db FILE]
//
// CSV: OUT holds the samples (one header row naming each column with its unit, then one row
// per sample); the events, metrics and parameters go next to it into OUT's stem + ".events.csv",
// ".metrics.csv", ".params.csv". JSON: the session bundle of session_bundle.h {"format",
// "session", "params", "columns" (names in table order), "units", "samples" (column name ->
// array), "ticks", "flags", "events", "metrics", "identified", "patient", "protocol"}, which
// `import` reads. SI units; joint angles (q, q_ref, command) and rad-valued metrics in degrees
// only with --degrees. Angles are in the model convention of core/gait/joints.h (hip_y > 0
// extension, knee_y > 0 flexion). MOT: the measured exoskeleton angles as an OpenSim motion file
// (degrees, gait2392's coordinates and signs, core/gait/opensim_coordinates.h).
//
// Pseudonymised unless --identified: the patient appears by code (with the clinical fields sex,
// height, weight, segment lengths, diagnosis, affected side); --identified adds name, birth year
// and the patient's notes. Every export is written to the audit log (who, which session, format,
// identified or not, file). Files are created owner-only (0600), written to temporary files
// first and renamed at the end: an error leaves no output behind.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <numbers>

#include "app/cli/clinic_commands.h"
#include "app/cli/clinic_support.h"
#include "app/cli/command_table.h"
#include "app/cli/session_backend.h"
#include "app/cli/session_bundle.h"
#include "core/gait/opensim_coordinates.h"
#include "database/audit_log.h"
#include "database/metric_repository.h"
#include "database/patient_repository.h"
#include "database/protocol_repository.h"
#include "database/sample_repository.h"

namespace exo::cli {
namespace {

struct Param {
  std::string name;
  nlohmann::json value;
  std::string unit;
};

std::string ParamText(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return CsvNumber(v.get<double>());
  return v.dump();
}

// writes to "<path>.part" files, renamed together by Commit()
class OutputSet {
 public:
  std::ofstream& Open(const std::filesystem::path& path) {
    paths_.push_back(path);
    try {
      CreateOwnerOnlyFile(Part(path));
    } catch (const UsageError&) {
      Discard();
      throw;
    }
    streams_.emplace_back(std::make_unique<std::ofstream>(Part(path), std::ios::binary));
    if (!*streams_.back()) {
      Discard();
      throw UsageError("cannot write '" + path.string() + "'");
    }
    return *streams_.back();
  }
  std::vector<std::string> Commit() {
    std::vector<std::string> names;
    for (auto& s : streams_) {
      s->close();
      if (!*s) {
        Discard();
        throw std::runtime_error("writing the export failed (disk full?)");
      }
    }
    for (const auto& p : paths_) {
      std::filesystem::rename(Part(p), p);
      names.push_back(p.string());
    }
    paths_.clear();
    return names;
  }
  ~OutputSet() { Discard(); }

 private:
  static std::filesystem::path Part(const std::filesystem::path& p) {
    return std::filesystem::path(p.string() + ".part");
  }
  void Discard() {
    streams_.clear();
    std::error_code ec;
    for (const auto& p : paths_) std::filesystem::remove(Part(p), ec);
    paths_.clear();
  }
  std::vector<std::filesystem::path> paths_;
  std::vector<std::unique_ptr<std::ofstream>> streams_;
};

nlohmann::json PatientBundleJson(const Patient& p, bool identified) {
  nlohmann::json j = PatientJson(p);
  for (const char* key : {"id", "created_at", "updated_at"}) j.erase(key);
  if (!identified) {
    for (const char* key : {"name", "birth_year", "notes"}) j.erase(key);
  }
  return j;
}

// the .mot file: OpenSim's Storage header, then time and the four coordinates in degrees
void WriteMot(std::ostream& s, int64_t id, const std::vector<Sample>& samples) {
  const double deg = 180.0 / std::numbers::pi;
  s << "exobalance session " << id << "\nversion=1\nnRows=" << samples.size()
    << "\nnColumns=" << 1 + kExoJointCount << "\ninDegrees=yes\nendheader\ntime";
  for (std::string_view name : kOpenSimCoordinates) s << "\t" << name;
  s << "\n";
  for (const Sample& x : samples) {
    s << CsvNumber(x.time_s);
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      s << "\t" << CsvNumber(deg * OpenSimCoordinate(static_cast<ExoJoint>(e), x.q[e]));
    }
    s << "\n";
  }
}

}  // namespace

int ExportCommand(const std::vector<std::string>& argv) {
  const Args args(argv, *FindCommandSpec("export", ""));
  const int64_t id = args.Integer("session", 0, 1, INT64_MAX);
  const std::string format = args.String("format", "");
  if (format != "csv" && format != "json" && format != "mot") {
    throw UsageError("--format must be csv, json or mot, got '" + format + "'");
  }
  const std::string out = args.String("out", "");
  if (out.empty()) throw UsageError("--out FILE is required");
  const std::filesystem::path out_path(out);
  {
    std::error_code ec;
    const auto parent = out_path.parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
      throw UsageError("--out: directory '" + parent.string() + "' does not exist");
    }
    if (std::filesystem::is_directory(out_path, ec)) {
      throw UsageError("--out '" + out + "' is a directory");
    }
  }
  const bool degrees = args.Flag("degrees") || format == "mot";
  const bool identified = args.Flag("identified");
  const std::string who = Actor(args);
  auto db = OpenDatabase(args, /*may_create=*/false);
  const SessionRecord session = RequireSession(*db, id);
  SampleRepository repo(*db);
  const std::vector<Sample> samples = repo.ReadSamples(id);
  if (format == "mot" && samples.empty()) {
    throw UsageError("session " + std::to_string(id) + " has no samples: there are no joint angles "
                     "to write as .mot");
  }
  const std::vector<int64_t> ticks = repo.ReadTicks(id);
  const std::vector<SessionEvent> events = repo.ReadEvents(id);
  std::vector<MetricValue> metrics = MetricRepository(*db).Read(id);
  if (degrees) {
    for (MetricValue& m : metrics) {
      if (m.unit == "rad") {
        m.value *= 180.0 / std::numbers::pi;
        m.unit = "deg";
      }
    }
  }
  std::optional<double> start_phase;
  for (const SessionEvent& e : events) {
    if (e.type == EventType::kInfo && e.code == kRunSettingsEventCode) start_phase = e.value;
  }
  std::optional<Patient> patient;
  std::optional<ProtocolRecord> protocol;
  if (session.patient_id) patient = PatientRepository(*db).Find(*session.patient_id);
  if (session.protocol_id) protocol = ProtocolRepository(*db).Find(*session.protocol_id);
  const std::string patient_code = patient ? patient->code : std::string();
  const std::string protocol_name = protocol ? protocol->name : std::string();
  const SessionParams& sp = session.params;
  auto opt = [](const auto& o) { return o ? nlohmann::json(*o) : nlohmann::json(); };
  std::vector<Param> params = {
      {"session_id", session.id, ""},
      {"status", std::string(SessionStatusName(session.status)), ""},
      {"mode", std::string(SessionModeName(sp.mode)), ""},
      {"controller", sp.controller, ""},
      {"patient_code", patient_code, ""},
      {"protocol_name", protocol_name, ""},
      {"duration_s", opt(sp.duration_s), "s"},
      {"gait_cycles", opt(sp.gait_cycles), "count"},
      {"start_phase", opt(start_phase), "1"},
      {"walking_speed_mps", sp.walking_speed_mps, "m/s"},
      {"body_weight_support_pct", sp.body_weight_support_pct, "%"},
      {"friction", sp.friction, "1"},
      {"f_max_hip_n", sp.f_max_hip_n, "N"},
      {"f_max_knee_n", sp.f_max_knee_n, "N"},
      {"f_min_n", sp.f_min_n, "N"},
      {"safety_threshold_n", sp.safety_threshold_n, "N"},
      {"seed", sp.seed, ""},
      {"planned_at", session.planned_at, "UTC"},
      {"started_at", session.started_at, "UTC"},
      {"ended_at", session.ended_at, "UTC"},
      {"run_by", session.run_by, ""},
      {"notes", session.notes, ""},
      {"dropped_samples", session.dropped_samples, "count"},
      {"dropped_events", session.dropped_events, "count"},
      {"angle_unit", degrees ? "deg" : "rad", ""},
      {"angle_convention", "model (core/gait/joints.h): hip > 0 extension, knee > 0 flexion", ""},
      {"force_frame", "segment's parent-joint frame, x forward, z up", ""},
      {"identified", identified, ""}};
  if (identified && patient) {
    params.push_back({"patient_name", patient->name, ""});
    params.push_back({"patient_birth_year", patient->birth_year, ""});
  }
  const std::vector<SampleColumn> columns = SampleColumns(degrees);

  OutputSet files;
  if (format == "mot") {
    WriteMot(files.Open(out_path), id, samples);
  } else if (format == "csv") {
    std::filesystem::path stem = out_path;
    if (stem.extension() == ".csv") stem.replace_extension();
    std::ofstream& s = files.Open(out_path);
    for (std::size_t c = 0; c < columns.size(); ++c) s << (c ? "," : "") << columns[c].name;
    s << "\n";
    for (const Sample& x : samples) {
      for (std::size_t c = 0; c < columns.size(); ++c) {
        s << (c ? "," : "")
          << (columns[c].text ? columns[c].text(x) : CsvNumber(columns[c].value(x)));
      }
      s << "\n";
    }
    std::ofstream& ev = files.Open(stem.string() + ".events.csv");
    ev << "time_s,type,code,value,message\n";
    for (const SessionEvent& e : events) {
      ev << CsvNumber(e.time_s) << "," << EventTypeName(e.type) << "," << e.code << ","
         << CsvNumber(e.value) << "," << CsvField(std::string(e.Message())) << "\n";
    }
    std::ofstream& me = files.Open(stem.string() + ".metrics.csv");
    me << "name,value,unit\n";
    for (const MetricValue& m : metrics) {
      me << CsvField(m.name) << "," << CsvNumber(m.value) << "," << CsvField(m.unit) << "\n";
    }
    std::ofstream& pa = files.Open(stem.string() + ".params.csv");
    pa << "name,value,unit\n";
    for (const Param& p : params) {
      pa << p.name << "," << CsvField(ParamText(p.value)) << "," << p.unit << "\n";
    }
  } else {
    nlohmann::json j;
    j["format"] = std::string(kBundleFormatPrefix) + std::to_string(kBundleVersion);
    j["session"] = SessionRecordJson(session);
    nlohmann::json pj = nlohmann::json::object();
    for (const Param& p : params) pj[p.name] = {{"value", p.value}, {"unit", p.unit}};
    j["params"] = pj;
    nlohmann::json units = nlohmann::json::object();
    nlohmann::json cols = nlohmann::json::object();
    for (const SampleColumn& c : columns) {
      units[c.name] = c.unit;
      nlohmann::json values = nlohmann::json::array();
      for (const Sample& x : samples) {
        if (c.text) {
          values.push_back(c.text(x));
        } else {
          const double v = c.value(x);
          values.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json());
        }
      }
      cols[c.name] = std::move(values);
    }
    nlohmann::json order = nlohmann::json::array();
    for (const SampleColumn& c : columns) order.push_back(c.name);
    j["columns"] = order;  // the sample columns in table order (JSON objects are unordered)
    j["units"] = units;
    j["sample_count"] = samples.size();
    j["samples"] = cols;
    j["ticks"] = ticks;  // the control loop's sample numbers: a gap is where samples were dropped
    nlohmann::json flags = nlohmann::json::array();
    for (const Sample& x : samples) flags.push_back(x.flags);
    j["flags"] = flags;  // every SampleFlags bit, also those without a column
    nlohmann::json ev = nlohmann::json::array();
    for (const SessionEvent& e : events) {
      ev.push_back({{"time_s", e.time_s},
                    {"type", std::string(EventTypeName(e.type))},
                    {"code", e.code},
                    {"value", e.value},
                    {"message", std::string(e.Message())}});
    }
    j["events"] = ev;
    nlohmann::json me = nlohmann::json::array();
    for (const MetricValue& m : metrics) {
      me.push_back({{"name", m.name},
                    {"value", std::isfinite(m.value) ? nlohmann::json(m.value) : nlohmann::json()},
                    {"unit", m.unit}});
    }
    j["metrics"] = me;
    j["identified"] = identified;
    j["patient"] = patient ? PatientBundleJson(*patient, identified) : nlohmann::json();
    j["protocol"] = protocol ? nlohmann::json({{"name", protocol->name},
                                               {"description", protocol->description},
                                               {"json", protocol->json}})
                             : nlohmann::json();
    files.Open(out_path) << j.dump(1) << "\n";
  }
  // the audit row and the files together: the row is committed only once the files exist
  Transaction tx(*db);
  AuditLog(*db).Append(who, "sessions", id, "export",
                       format + (identified ? ", identified" : ", pseudonymised") + " -> " +
                           std::filesystem::absolute(out_path).string());
  const std::vector<std::string> written = files.Commit();
  tx.Commit();
  std::cout << "session " << id << ": " << samples.size() << " samples, " << events.size()
            << " events, " << metrics.size() << " metrics"
            << (identified ? " (identified)" : " (pseudonymised)") << " ->";
  for (const std::string& w : written) std::cout << " " << w;
  std::cout << "\n";
  return 0;
}

}  // namespace exo::cli
