#include "app/gui/session_launcher.h"

#include <filesystem>
#include <stdexcept>

#include "app/gui/recorded_session.h"
#include "app/wiring/controllers.h"
#include "core/hw/can_backend.h"
#include "core/sim/exo_simulation.h"
#include "core/sim/protocol.h"
#include "core/sim/sim_backend.h"
#include "database/database.h"
#include "database/protocol_repository.h"
#include "database/session_repository.h"

namespace exo::gui {
namespace {

SessionConfig sessionConfig(const ui::SessionRequest& request) {
  const SessionParams& p = request.plan.params;
  SessionConfig config;
  config.duration_s = p.duration_s.value_or(0);
  config.gait_cycles = p.gait_cycles.value_or(0);
  config.realtime = request.realtime;
  config.stop_on_fall = request.stop_on_fall;
  config.recent_samples = 1024;
  config.safety.force_threshold_n = p.safety_threshold_n;
  config.Validate();
  return config;
}

class SimulatedSession final : public RecordedSession {
 public:
  SimulatedSession(const std::string& db_file, int64_t id, const ui::SessionRequest& request,
                   const Protocol* protocol, std::shared_ptr<const ReferenceGait> gait)
      : RecordedSession(db_file, id) {
    const SessionParams& p = request.plan.params;
    app::ControllerSet controllers = app::MakeControllers(p.controller, std::nullopt);
    SimConfig sim;
    sim.friction = p.friction;
    sim.body_weight_support = p.body_weight_support_pct / 100.0;
    sim.force.f_max_hip = p.f_max_hip_n;
    sim.force.f_max_knee = p.f_max_knee_n;
    sim.force.f_min = p.f_min_n;
    if (request.control_dt_s > 0) sim.control_dt = request.control_dt_s;
    sim.Validate();
    auto simulation = std::make_unique<ExoSimulation>(sim, gait);
    if (protocol) simulation->SetProtocol(*protocol, p.seed);
    const SessionConfig config = sessionConfig(request);
    backend_ = std::make_unique<SimBackend>(std::move(simulation), config.start_phase);
    BackendParts parts;
    parts.backend = backend_.get();
    parts.view_model = backend_->Model();
    SimBackend* b = backend_.get();
    parts.copy_pose = [b](const StateTap&, double* out) { b->CopyQpos(out); };
    Start(request, config, std::move(parts), std::move(controllers), gait);
  }
  ~SimulatedSession() override { EndIfRunning(); }  // while the backend exists

 private:
  std::unique_ptr<SimBackend> backend_;
};

void drain(hw::CanBackend& backend, SampleSink& sink) {
  SessionEvent events[64];
  for (std::size_t n; (n = backend.TakeEvents(events, 64)) > 0;) {
    for (std::size_t i = 0; i < n; ++i) sink.PushEvent(events[i]);
  }
}

// The exoskeleton's four drives over CAN (core/hw). The other joints and the pelvis are
// estimated by the backend; the live view draws the model in that pose.
class HardwareSession final : public RecordedSession {
 public:
  HardwareSession(const std::string& db_file, int64_t id, const ui::SessionRequest& request,
                  const std::string& hw_config, std::shared_ptr<const ReferenceGait> gait,
                  const mjModel* view_model)
      : RecordedSession(db_file, id) {
    const SessionParams& p = request.plan.params;
    app::ControllerSet controllers = app::MakeControllers(p.controller, std::nullopt);
    hw::CanBackendOptions o;
    o.plugin = request.can_plugin;
    o.interface = request.can_interface;
    o.control_period_s = request.control_dt_s > 0 ? request.control_dt_s : SimConfig{}.control_dt;
    o.gait = gait;
    o.interaction_min_force_n = p.f_min_n;
    backend_ = std::make_unique<hw::CanBackend>(hw::LoadHwConfig(hw_config), o);
    backend_->Connect();  // boot, configure, enable: before the session clock starts
    SessionConfig config = sessionConfig(request);
    config.realtime = true;  // hardware runs on the wall clock, never in batch mode
    BackendParts parts;
    parts.backend = backend_.get();
    parts.view_model = view_model;
    parts.copy_pose = [](const StateTap& tap, double* out) { tap.CopyPose(out); };
    hw::CanBackend* b = backend_.get();
    parts.after_loop = [b](SampleSink& sink) {
      drain(*b, sink);  // what the runner left when it ended
      const bool released = b->Shutdown();
      drain(*b, sink);
      if (!released) {
        throw std::runtime_error("the drives were not released in time; check them before the "
                                 "patient leaves the exoskeleton");
      }
    };
    Start(request, config, std::move(parts), std::move(controllers), gait, backend_->TakeSetupLog());
  }
  ~HardwareSession() override { EndIfRunning(); }

 private:
  std::unique_ptr<hw::CanBackend> backend_;
};

}  // namespace

GuiSessionLauncher::GuiSessionLauncher(std::string db_file, std::shared_ptr<const ReferenceGait> gait,
                                       std::string hw_config)
    : db_file_(std::move(db_file)),
      gait_(std::move(gait)),
      hw_config_(std::move(hw_config)),
      view_model_(LoadModel(DefaultModelPath())) {}

std::string GuiSessionLauncher::DefaultHwConfigPath() {
  return std::string(EXO_RESOURCE_DIR) + "/hw/exo_drives.json";
}

std::vector<std::string> GuiSessionLauncher::controllerNames() const { return app::ControllerNames(); }

std::string GuiSessionLauncher::hardwareUnavailableReason() const {
  if (!std::filesystem::exists(hw_config_)) {
    return "The exoskeleton's drive configuration " + hw_config_ +
           " is missing: sessions can run in simulation only until it is installed.";
  }
  return "";
}

std::unique_ptr<ui::LiveSession> GuiSessionLauncher::start(const ui::SessionRequest& request) {
  const SessionParams& p = request.plan.params;
  const bool hardware = p.mode == SessionMode::kHardware;
  if (hardware && !hardwareUnavailableReason().empty()) throw std::runtime_error(hardwareUnavailableReason());
  // everything that can refuse the request runs before the session is planned
  app::MakeControllers(p.controller, std::nullopt);
  Database db(db_file_);
  std::optional<Protocol> protocol;
  if (request.plan.protocol_id) {
    const ProtocolRecord record = ProtocolRepository(db).Get(*request.plan.protocol_id);
    protocol = Protocol::FromJson(record.json, "protocol '" + record.name + "'");
  }
  SessionRepository sessions(db);
  const int64_t id = sessions.CreatePlanned(request.plan, request.who);
  try {
    if (hardware) {
      // on the exoskeleton the protocol is recorded with the session; the therapist applies it
      return std::make_unique<HardwareSession>(db_file_, id, request, hw_config_, gait_, view_model_.get());
    }
    return std::make_unique<SimulatedSession>(db_file_, id, request, protocol ? &*protocol : nullptr, gait_);
  } catch (const std::exception& e) {
    try {
      if (sessions.Get(id).status == SessionStatus::kPlanned) {
        sessions.MarkAborted(id, request.who, std::string("could not start: ") + e.what());
      }
    } catch (const std::exception&) {
      // the planned session stays planned; the message below says why it did not start
    }
    throw;
  }
}

}  // namespace exo::gui
