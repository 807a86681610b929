#include "app/gui/session_launcher.h"

#include <filesystem>
#include <stdexcept>

#include "app/gui/recorded_session.h"
#include "app/wiring/controllers.h"
#include "app/wiring/session_service.h"
#include "core/install/data_dirs.h"
#include "core/sim/exo_simulation.h"

namespace exo::gui {

GuiSessionLauncher::GuiSessionLauncher(std::string db_file, std::shared_ptr<const ReferenceGait> gait,
                                       std::string hw_config)
    : db_file_(std::move(db_file)),
      gait_(std::move(gait)),
      hw_config_(std::move(hw_config)),
      view_model_(LoadModel(DefaultModelPath())) {}

std::string GuiSessionLauncher::DefaultHwConfigPath() {
  return exo::ResourceDir() + "/hw/exo_drives.json";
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
  const bool hardware = request.plan.params.mode == SessionMode::kHardware;
  if (hardware && !hardwareUnavailableReason().empty()) {
    throw std::runtime_error(hardwareUnavailableReason());
  }
  app::SessionStart start;
  start.plan = request.plan;
  start.who = request.who;
  start.realtime = request.realtime;
  start.stop_on_fall = request.stop_on_fall;
  start.control_dt_s = request.control_dt_s;
  // on the exoskeleton the protocol is recorded with the session; the therapist applies it
  start.hw_config = hw_config_;
  start.can_plugin = request.can_plugin;
  start.can_interface = request.can_interface;
  return std::make_unique<RecordedSession>(
      app::ServiceSession::Start(db_file_, gait_, start, view_model_.get()));
}

}  // namespace exo::gui
