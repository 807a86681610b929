// exobalance-cli export --db FILE --session N --format csv|json [--degrees] --out FILE
//
// CSV: OUT holds the samples (one header row naming each column with its unit, then one row
// per sample); the events, metrics and parameters go next to it into OUT's stem + ".events.csv",
// ".metrics.csv", ".params.csv". JSON: one object {"session", "params", "columns" (names in
// table order), "units", "samples" (column name -> array), "events", "metrics"}. SI units; joint angles (q, q_ref, command) and
// rad-valued metrics in degrees only with --degrees. Angles are in the model convention of
// core/gait/joints.h (hip_y > 0 extension, knee_y > 0 flexion). Everything is written to
// temporary files first and renamed at the end: an error leaves no output behind.

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <numbers>

#include "app/cli/clinic_commands.h"
#include "app/cli/clinic_support.h"
#include "app/cli/session_backend.h"
#include "database/metric_repository.h"
#include "database/patient_repository.h"
#include "database/protocol_repository.h"
#include "database/sample_repository.h"

namespace exo::cli {
namespace {

struct Column {
  std::string name;  // includes the unit suffix
  std::string unit;
  std::function<double(const Sample&)> value;
  std::function<std::string(const Sample&)> text;  // set for non-numeric columns
};

const char* ForceLegName(ForceLeg leg) {
  switch (leg) {
    case ForceLeg::kNone: return "none";
    case ForceLeg::kRightThigh: return "right_thigh";
    case ForceLeg::kLeftThigh: return "left_thigh";
    case ForceLeg::kRightShank: return "right_shank";
    case ForceLeg::kLeftShank: return "left_shank";
  }
  return "none";
}

std::vector<Column> SampleColumns(bool degrees) {
  const double a = degrees ? 180.0 / std::numbers::pi : 1.0;
  const std::string au = degrees ? "deg" : "rad";
  std::vector<Column> c;
  c.push_back({"time_s", "s", [](const Sample& s) { return s.time_s; }, {}});
  c.push_back({"phase", "1", [](const Sample& s) { return s.phase; }, {}});
  const std::pair<const char*, std::array<double, kExoJointCount> Sample::*> angles[] = {
      {"q", &Sample::q}, {"q_ref", &Sample::q_ref}, {"command", &Sample::command}};
  for (const auto& [prefix, member] : angles) {
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      c.push_back({std::string(prefix) + "_" + std::string(kExoJointKeys[e]) + "_" + au, au,
                   [member, e, a](const Sample& s) { return (s.*member)[e] * a; }, {}});
    }
  }
  const std::pair<const char*, std::array<double, 2> Sample::*> points[] = {
      {"zmp", &Sample::zmp}, {"cop", &Sample::cop}, {"support_centre", &Sample::support_centre}};
  for (const auto& [prefix, member] : points) {
    for (int k = 0; k < 2; ++k) {
      c.push_back({std::string(prefix) + (k == 0 ? "_x_m" : "_y_m"), "m",
                   [member, k](const Sample& s) { return (s.*member)[k]; }, {}});
    }
  }
  c.push_back({"zmp_support_scale", "1", [](const Sample& s) { return s.zmp_support_scale; }, {}});
  c.push_back({"zmp_margin_m", "m", [](const Sample& s) { return s.zmp_margin_m; }, {}});
  c.push_back({"xcom_margin_m", "m", [](const Sample& s) { return s.xcom_margin_m; }, {}});
  c.push_back({"support_points", "count",
               [](const Sample& s) { return static_cast<double>(s.support_points); }, {}});
  c.push_back({"pelvis_x_m", "m", [](const Sample& s) { return s.pelvis_x_m; }, {}});
  c.push_back({"pelvis_z_m", "m", [](const Sample& s) { return s.pelvis_z_m; }, {}});
  const char* axes[] = {"force_x_n", "force_y_n", "force_z_n"};
  for (int k = 0; k < 3; ++k) {
    c.push_back({axes[k], "N", [k](const Sample& s) { return s.force[k]; }, {}});
  }
  c.push_back({"force_n", "N", [](const Sample& s) { return s.force_n; }, {}});
  c.push_back({"force_leg", "segment", {},
               [](const Sample& s) { return std::string(ForceLegName(s.force_leg)); }});
  const std::pair<const char*, uint32_t> flags[] = {
      {"balanced", kSampleBalanced},   {"zmp_inside", kSampleZmpInside},
      {"perturbed", kSamplePerturbed},
      {"fallen", kSampleFallen},       {"abnormal", kSampleAbnormal},
      {"corrected", kSampleCorrected}, {"safety_hold", kSampleSafetyHold},
      {"force_above_threshold", kSampleForceAboveThreshold}};
  for (const auto& [name, bit] : flags) {
    c.push_back({name, "0/1", [bit](const Sample& s) { return (s.flags & bit) ? 1.0 : 0.0; }, {}});
  }
  return c;
}

std::string Number(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

struct Param {
  std::string name;
  nlohmann::json value;
  std::string unit;
};

std::string ParamText(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return Number(v.get<double>());
  return v.dump();
}

// writes to "<path>.part" files, renamed together by Commit()
class OutputSet {
 public:
  std::ofstream& Open(const std::filesystem::path& path) {
    paths_.push_back(path);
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

}  // namespace

int ExportCommand(const std::vector<std::string>& argv) {
  const Args args(argv, {"db", "session", "format", "out"}, {"degrees"});
  if (!args.Has("session")) throw UsageError("--session N is required");
  const int64_t id = args.Integer("session", 0, 1, INT64_MAX);
  const std::string format = args.String("format", "");
  if (format != "csv" && format != "json") {
    throw UsageError("--format must be csv or json, got '" + format + "'");
  }
  const auto out = args.Optional("out");
  if (!out || out->empty()) throw UsageError("--out FILE is required");
  const std::filesystem::path out_path(*out);
  {
    std::error_code ec;
    const auto parent = out_path.parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
      throw UsageError("--out: directory '" + parent.string() + "' does not exist");
    }
    if (std::filesystem::is_directory(out_path, ec)) {
      throw UsageError("--out '" + *out + "' is a directory");
    }
  }
  const bool degrees = args.Flag("degrees");
  auto db = OpenDatabase(args, /*may_create=*/false);
  const SessionRecord session = RequireSession(*db, id);
  SampleRepository repo(*db);
  const std::vector<Sample> samples = repo.ReadSamples(id);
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
  std::string patient_code, protocol_name;
  if (session.patient_id) {
    if (auto p = PatientRepository(*db).Find(*session.patient_id)) patient_code = p->code;
  }
  if (session.protocol_id) {
    if (auto p = ProtocolRepository(*db).Find(*session.protocol_id)) protocol_name = p->name;
  }
  const SessionParams& sp = session.params;
  auto opt = [](const auto& o) { return o ? nlohmann::json(*o) : nlohmann::json(); };
  const std::vector<Param> params = {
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
      {"force_frame", "segment's parent-joint frame, x forward, z up", ""}};
  const std::vector<Column> columns = SampleColumns(degrees);

  OutputSet files;
  if (format == "csv") {
    std::filesystem::path stem = out_path;
    if (stem.extension() == ".csv") stem.replace_extension();
    std::ofstream& s = files.Open(out_path);
    for (std::size_t c = 0; c < columns.size(); ++c) s << (c ? "," : "") << columns[c].name;
    s << "\n";
    for (const Sample& x : samples) {
      for (std::size_t c = 0; c < columns.size(); ++c) {
        s << (c ? "," : "") << (columns[c].text ? columns[c].text(x) : Number(columns[c].value(x)));
      }
      s << "\n";
    }
    std::ofstream& ev = files.Open(stem.string() + ".events.csv");
    ev << "time_s,type,code,value,message\n";
    for (const SessionEvent& e : events) {
      ev << Number(e.time_s) << "," << EventTypeName(e.type) << "," << e.code << ","
         << Number(e.value) << "," << CsvField(std::string(e.Message())) << "\n";
    }
    std::ofstream& me = files.Open(stem.string() + ".metrics.csv");
    me << "name,value,unit\n";
    for (const MetricValue& m : metrics) {
      me << CsvField(m.name) << "," << Number(m.value) << "," << CsvField(m.unit) << "\n";
    }
    std::ofstream& pa = files.Open(stem.string() + ".params.csv");
    pa << "name,value,unit\n";
    for (const Param& p : params) {
      pa << p.name << "," << CsvField(ParamText(p.value)) << "," << p.unit << "\n";
    }
  } else {
    nlohmann::json j;
    j["format"] = "exobalance-session-export-1";
    j["session"] = SessionRecordJson(session);
    nlohmann::json pj = nlohmann::json::object();
    for (const Param& p : params) pj[p.name] = {{"value", p.value}, {"unit", p.unit}};
    j["params"] = pj;
    nlohmann::json units = nlohmann::json::object();
    nlohmann::json cols = nlohmann::json::object();
    for (const Column& c : columns) {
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
    for (const Column& c : columns) order.push_back(c.name);
    j["columns"] = order;  // the sample columns in table order (JSON objects are unordered)
    j["units"] = units;
    j["sample_count"] = samples.size();
    j["samples"] = cols;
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
    files.Open(out_path) << j.dump(1) << "\n";
  }
  const std::vector<std::string> written = files.Commit();
  std::cout << "session " << id << ": " << samples.size() << " samples, " << events.size()
            << " events, " << metrics.size() << " metrics ->";
  for (const std::string& w : written) std::cout << " " << w;
  std::cout << "\n";
  return 0;
}

}  // namespace exo::cli
