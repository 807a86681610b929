// exobalance-cli session run --db FILE [--patient CODE] [--protocol NAME|FILE] --controller NAME
//     [--seconds S | --cycles N] [--seed N] [--friction F] [--bws SHARE] [--phase P] [--by WHO]
//     [--notes TEXT] [--realtime] [--json] [--backend sim|can] [--model FILE]
//     [--wearer auto|reference|bdmg] [--can-plugin P --can-interface I --hw-config FILE]
//     [--frames DIR [--frame-every N]]
// exobalance-cli session list --db FILE [--patient CODE] [--json]
// exobalance-cli session show --db FILE --id N [--json]
//
// A run checks every input, then hands the session to the session service
// (app/wiring/session_service.h, the same one the GUI calls): plan, record, run, store the
// metrics, finish with the status its outcome gives (completed, fell or aborted).

#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "app/cli/clinic_commands.h"
#include "app/cli/clinic_support.h"
#include "app/cli/session_backend.h"
#include "core/sim/exo_simulation.h"
#include "core/sim/mujoco_handles.h"
#include "core/metrics/metric_values.h"
#include "database/metric_repository.h"
#include "database/patient_repository.h"
#include "database/protocol_repository.h"
#include "database/sample_repository.h"
#include "database/session_repository.h"
#include "database/sqlite_recorder.h"
#include "database/validation.h"

namespace exo::cli {
namespace {

// what the command line asks for besides the session parameters
struct RunRequest {
  std::string controller;
  std::optional<std::string> model_path;
  app::WearerChoice wearer = app::WearerChoice::kAuto;
  std::optional<Protocol> protocol;
  SessionConfig session;
  double friction = SimConfig{}.friction;
  double body_weight_support = 0;  ///< share of m g, [0, 0.5]
  uint64_t seed = 1;
};

struct ResolvedProtocol {
  std::optional<int64_t> id;
  std::optional<Protocol> protocol;
  std::string name;
  bool imported = false;
};

// a stored protocol by name, else a file (imported when the database lacks it)
ResolvedProtocol ResolveProtocol(const Database& db, const std::string& ref,
                                 const std::string& who) {
  ProtocolRepository repo(db);
  ResolvedProtocol r;
  if (auto stored = repo.FindByName(ref)) {
    r.id = stored->id;
    r.name = stored->name;
    try {
      r.protocol = Protocol::FromJson(stored->json, "'" + stored->name + "' in " + db.path());
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    return r;
  }
  std::ifstream in(ref, std::ios::binary);
  if (!in) {
    throw UsageError("--protocol '" + ref + "' is neither a protocol in " + db.path() +
                     " (see 'protocol list') nor a readable file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  Protocol p;
  try {
    p = Protocol::FromJson(text.str(), ref);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  r.protocol = p;
  r.name = p.name;
  if (auto stored = repo.FindByName(p.name)) {
    bool same = stored->json == text.str();
    if (!same) {
      try {
        same = Protocol::FromJson(stored->json).ToJson() == p.ToJson();
      } catch (const std::invalid_argument&) {
        same = false;
      }
    }
    if (!same) {
      throw UsageError("protocol file '" + ref + "' is named '" + p.name + "', but " + db.path() +
                       " holds a different protocol of that name; rename it and import it");
    }
    r.id = stored->id;
    return r;
  }
  ProtocolRecord record = ToProtocolRecord(p, text.str());
  try {
    ValidateProtocol(record);
    r.id = repo.Add(record, who);
  } catch (const ValidationError& e) {
    throw UsageError(std::string("protocol file ") + ref + ": " + e.what());
  }
  r.imported = true;
  return r;
}

nlohmann::json MetricsJson(const std::vector<MetricValue>& metrics) {
  nlohmann::json j = nlohmann::json::object();
  for (const MetricValue& m : metrics) j[m.name] = {{"value", m.value}, {"unit", m.unit}};
  return j;
}

double MetricOr(const std::vector<MetricValue>& metrics, const std::string& name, double fallback) {
  for (const MetricValue& m : metrics) {
    if (m.name == name) return m.value;
  }
  return fallback;
}

int Run(const std::vector<std::string>& argv) {
  const Args args(argv,
                  {"db", "patient", "protocol", "controller", "seconds", "cycles", "seed",
                   "friction", "bws", "phase", "by", "notes", "backend", "model", "wearer",
                   "can-plugin", "can-interface", "hw-config", "frames", "frame-every"},
                  {"realtime", "json"});
  // --- every input checked before anything is written ---
  const std::string who = Actor(args);
  const BackendChoice backend = ChooseBackend(args);
  RunRequest request;
  if (!args.Has("controller")) throw UsageError("--controller NAME is required");
  request.controller = args.String("controller", "");
  {
    bool known = false;
    std::string list;
    for (const std::string& n : app::ControllerNames()) {
      known |= n == request.controller;
      list += (list.empty() ? "" : ", ") + n;
    }
    if (!known) {
      throw UsageError("unknown controller '" + request.controller + "'; known: " + list);
    }
  }
  request.model_path = args.Optional("model");
  request.wearer = WearerOption(args);
  if (args.Has("seconds") && args.Has("cycles")) {
    throw UsageError("give either --seconds or --cycles, not both");
  }
  SessionParams params;
  params.controller = request.controller;
  params.mode = backend.mode;
  if (args.Has("cycles")) {
    const int cycles = static_cast<int>(args.Integer("cycles", 1, 1, limits::kMaxGaitCycles));
    request.session.duration_s = 0;
    request.session.gait_cycles = cycles;
    params.gait_cycles = cycles;
  } else {
    const double seconds = args.Number("seconds", 10, 0.02, limits::kMaxDurationS);
    request.session.duration_s = seconds;
    params.duration_s = seconds;
  }
  request.session.start_phase = args.Number("phase", 0, 0, 0.999999);
  request.session.realtime = args.Flag("realtime") || backend.mode == SessionMode::kHardware;
  request.seed = static_cast<uint64_t>(args.Integer("seed", 1, 0, 1LL << 62));
  request.friction = args.Number("friction", SimConfig{}.friction, limits::kMinFriction, limits::kMaxFriction);
  request.body_weight_support = args.Number("bws", 0.0, 0.0, 0.5);
  params.seed = request.seed;
  params.friction = request.friction;
  params.body_weight_support_pct = 100.0 * request.body_weight_support;
  std::shared_ptr<const ReferenceGait> gait;
  std::string wearer_name;
  try {
    gait = std::make_shared<const ReferenceGait>(ReferenceGait::LoadDeepMimic(DefaultGaitPath()));
    params.walking_speed_mps = std::min(gait->Speed(), limits::kMaxWalkingSpeedMps);
    ValidateSessionParams(params);
    // builds the controllers once now, so a missing model is refused before anything is written
    const app::ControllerSet set =
        app::MakeControllers(request.controller, request.model_path, request.wearer);
    wearer_name = std::string(set.wearer->Name());
  } catch (const ValidationError& e) {
    throw UsageError(e.what());
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
  auto db = OpenDatabase(args, /*may_create=*/false);
  SessionPlan plan;
  plan.params = params;
  plan.notes = args.String("notes", "");
  std::string patient_code;
  if (auto code = args.Optional("patient")) {
    const Patient p = RequirePatient(*db, *code);
    plan.patient_id = p.id;
    patient_code = p.code;
  }
  ResolvedProtocol protocol;
  if (auto ref = args.Optional("protocol")) {
    protocol = ResolveProtocol(*db, *ref, who);
    plan.protocol_id = protocol.id;
    request.protocol = protocol.protocol;
  }

  // --- plan, record, run, store metrics, finish: the session service ---
  app::SessionStart start;
  start.plan = plan;
  start.who = who;
  start.start_phase = request.session.start_phase;
  start.realtime = request.session.realtime;
  start.model_path = request.model_path;
  start.wearer = request.wearer;
  start.hw_config = backend.hw_config;
  start.can_plugin = backend.can_plugin;
  start.can_interface = backend.can_interface;
  start.frames_dir = args.Optional("frames");
  start.frame_every = static_cast<int>(args.Integer("frame-every", 5, 1, 1000));
  if (start.frames_dir && (start.realtime || backend.mode == SessionMode::kHardware)) {
    throw UsageError("--frames renders simulated sessions in batch mode only (no --realtime, "
                     "no --backend can)");
  }
  if (backend.mode == SessionMode::kHardware && request.protocol) {
    std::cerr << "note: on --backend can the protocol '" << request.protocol->name
              << "' is recorded with the session; its perturbations are applied by the "
                 "therapist or by exobalance-drive-sim --protocol, not by the CLI\n";
  }
  app::StoredSessionResult result;
  try {
    result = app::RunStoredSession(*args.Optional("db"), gait, start);
  } catch (const ValidationError& e) {
    throw UsageError(e.what());
  }
  if (!result.backend_summary.empty()) std::cerr << result.backend_summary << "\n";
  const int64_t id = result.session_id;
  const std::vector<MetricValue>& metrics = result.metric_values;
  const SessionRecord record = SessionRepository(*db).Get(id);
  struct {
    int64_t samples_written, events_written, dropped_samples, dropped_events;
  } stats{result.samples_written, result.events_written, result.dropped_samples,
          result.dropped_events};

  if (args.Flag("json")) {
    nlohmann::json j;
    j["session_id"] = id;
    j["status"] = std::string(SessionStatusName(record.status));
    j["outcome"] = SessionOutcomeName(result.outcome);
    j["controller"] = request.controller;
    j["wearer"] = wearer_name;
    j["patient"] = patient_code.empty() ? nlohmann::json() : nlohmann::json(patient_code);
    j["protocol"] = protocol.name.empty() ? nlohmann::json() : nlohmann::json(protocol.name);
    j["protocol_imported"] = protocol.imported;
    j["start_phase"] = request.session.start_phase;
    j["seconds"] = result.seconds;
    j["wall_seconds"] = result.wall_seconds;
    j["samples_written"] = stats.samples_written;
    j["events_written"] = stats.events_written;
    j["dropped_samples"] = stats.dropped_samples;
    j["dropped_events"] = stats.dropped_events;
    j["metrics"] = MetricsJson(metrics);
    // Table 11 on foot pressure (the CoP), and the cart-table ZMP's shares, as simulate has them
    nlohmann::json support, cart_table_support;
    for (int k : kSupportLevels) {
      support[std::to_string(k)] = MetricOr(metrics, "support_pct_" + std::to_string(k), 0);
      cart_table_support[std::to_string(k)] =
          MetricOr(metrics, "cart_table_support_pct_" + std::to_string(k), 0);
    }
    j["zmp_support_pct"] = support;
    j["cart_table_zmp_support_pct"] = cart_table_support;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "session " << id << ": " << SessionStatusName(record.status) << " ("
              << SessionOutcomeName(result.outcome) << " after " << result.seconds
              << " s), controller " << request.controller << ", wearer " << wearer_name << ", "
              << stats.samples_written << " samples";
    if (stats.dropped_samples + stats.dropped_events > 0) {
      std::cout << " (" << stats.dropped_samples << " samples, " << stats.dropped_events
                << " events dropped)";
    }
    std::cout << "\n  CoP (foot pressure) in support domain 20/40/60/80/100 %:";
    for (int k : kSupportLevels) {
      std::cout << " " << MetricOr(metrics, "support_pct_" + std::to_string(k), 0);
    }
    std::cout << "\n  cart-table ZMP in support polygon 20/40/60/80/100 %:";
    for (int k : kSupportLevels) {
      std::cout << " " << MetricOr(metrics, "cart_table_support_pct_" + std::to_string(k), 0);
    }
    std::cout << "\n  tracking error (rad):";
    for (auto key : kExoJointKeys) {
      std::cout << " " << key << " " << MetricOr(metrics, "tracking_error_" + std::string(key), 0);
    }
    std::cout << "\n  peak interaction force " << MetricOr(metrics, "peak_force", 0) << " N ("
              << MetricOr(metrics, "time_above_force_threshold", 0) << " s above the safety threshold)"
              << ", falls " << MetricOr(metrics, "falls", 0) << ", distance "
              << MetricOr(metrics, "distance", 0) << " m\n";
  }
  if (!result.error.empty()) {
    std::cerr << "session " << id << ": " << result.error << "\n";
    return 1;
  }
  return 0;
}

std::string SessionLength(const SessionParams& p) {
  std::ostringstream s;
  if (p.duration_s) s << *p.duration_s << " s";
  if (p.gait_cycles) s << *p.gait_cycles << " cycles";
  return s.str();
}

int List(const std::vector<std::string>& argv) {
  const Args args(argv, {"db", "patient"}, {"json"});
  auto db = OpenDatabase(args, /*may_create=*/false);
  SessionRepository repo(*db);
  std::vector<SessionRecord> list;
  if (auto code = args.Optional("patient")) {
    list = repo.ListByPatient(RequirePatient(*db, *code).id);
  } else {
    list = repo.ListAll();
  }
  PatientRepository patients(*db);
  ProtocolRepository protocols(*db);
  SampleRepository samples(*db);
  nlohmann::json j = nlohmann::json::array();
  if (!args.Flag("json")) {
    std::cout << std::left << std::setw(6) << "id" << std::setw(12) << "status" << std::setw(10)
              << "patient" << std::setw(18) << "protocol" << std::setw(12) << "controller"
              << std::setw(12) << "length" << std::setw(9) << "samples" << std::setw(6) << "fell"
              << "started\n";
  }
  for (const SessionRecord& s : list) {
    std::string patient, protocol;
    if (s.patient_id) {
      if (auto p = patients.Find(*s.patient_id)) patient = p->code;
    }
    if (s.protocol_id) {
      if (auto p = protocols.Find(*s.protocol_id)) protocol = p->name;
    }
    bool fell = s.status == SessionStatus::kFell;
    for (const SessionEvent& e : samples.ReadEvents(s.id)) fell |= e.type == EventType::kFall;
    const int64_t n = samples.CountSamples(s.id);
    if (args.Flag("json")) {
      nlohmann::json row = SessionRecordJson(s);
      row["patient_code"] = patient;
      row["protocol_name"] = protocol;
      row["samples"] = n;
      row["fell"] = fell;
      j.push_back(row);
    } else {
      std::cout << std::left << std::setw(6) << s.id << std::setw(12)
                << SessionStatusName(s.status) << std::setw(10) << patient << std::setw(18)
                << protocol << std::setw(12) << s.params.controller << std::setw(12)
                << SessionLength(s.params) << std::setw(9) << n << std::setw(6)
                << (fell ? "yes" : "no") << s.started_at << "\n";
    }
  }
  if (args.Flag("json")) std::cout << j.dump() << "\n";
  return 0;
}

int Show(const std::vector<std::string>& argv) {
  const Args args(argv, {"db", "id"}, {"json"});
  if (!args.Has("id")) throw UsageError("--id N is required");
  const int64_t id = args.Integer("id", 0, 1, INT64_MAX);
  auto db = OpenDatabase(args, /*may_create=*/false);
  const SessionRecord s = RequireSession(*db, id);
  std::optional<Patient> patient;
  std::optional<ProtocolRecord> protocol;
  if (s.patient_id) patient = PatientRepository(*db).Find(*s.patient_id);
  if (s.protocol_id) protocol = ProtocolRepository(*db).Find(*s.protocol_id);
  SampleRepository samples(*db);
  const std::vector<SessionEvent> events = samples.ReadEvents(id);
  const std::vector<MetricValue> metrics = MetricRepository(*db).Read(id);
  const int64_t n = samples.CountSamples(id);
  if (args.Flag("json")) {
    nlohmann::json j = SessionRecordJson(s);
    j["patient"] = patient ? PatientJson(*patient) : nlohmann::json();
    j["protocol"] = protocol ? ProtocolJson(*protocol) : nlohmann::json();
    j["samples"] = n;
    nlohmann::json ev = nlohmann::json::array();
    for (const SessionEvent& e : events) {
      ev.push_back({{"time_s", e.time_s},
                    {"type", std::string(EventTypeName(e.type))},
                    {"code", e.code},
                    {"value", e.value},
                    {"message", std::string(e.Message())}});
    }
    j["events"] = ev;
    j["metrics"] = MetricsJson(metrics);
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::cout << "session " << s.id << ": " << SessionStatusName(s.status) << ", "
            << SessionModeName(s.params.mode) << ", controller " << s.params.controller << ", "
            << SessionLength(s.params) << ", seed " << s.params.seed << ", friction "
            << s.params.friction << ", body-weight support " << s.params.body_weight_support_pct
            << " %\n";
  std::cout << "  patient " << (patient ? patient->code : std::string("-")) << ", protocol "
            << (protocol ? protocol->name : std::string("-")) << "\n";
  std::cout << "  planned " << s.planned_at << ", started " << s.started_at << ", ended "
            << s.ended_at << ", run by " << s.run_by << "\n";
  if (!s.notes.empty()) std::cout << "  notes: " << s.notes << "\n";
  std::cout << "  " << n << " samples, " << events.size() << " events";
  if (s.dropped_samples + s.dropped_events > 0) {
    std::cout << " (dropped: " << s.dropped_samples << " samples, " << s.dropped_events
              << " events)";
  }
  std::cout << "\n  events:\n";
  for (const SessionEvent& e : events) {
    std::cout << "    " << std::fixed << std::setprecision(3) << e.time_s << " s  "
              << EventTypeName(e.type) << "  " << e.Message() << "\n";
  }
  std::cout.unsetf(std::ios::floatfield);
  std::cout << std::setprecision(6) << "  metrics:\n";
  for (const MetricValue& m : metrics) {
    std::cout << "    " << std::left << std::setw(32) << m.name << m.value << " " << m.unit << "\n";
  }
  return 0;
}

}  // namespace

int SessionCommand(const std::vector<std::string>& args) {
  const std::string sub = args.empty() ? "" : args[0];
  const std::vector<std::string> rest(args.begin() + (args.empty() ? 0 : 1), args.end());
  if (sub == "run") return Run(rest);
  if (sub == "list") return List(rest);
  if (sub == "show") return Show(rest);
  throw UsageError("session needs a subcommand: run, list or show, got '" + sub + "'");
}

}  // namespace exo::cli
