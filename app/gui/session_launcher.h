#pragma once
// The GUI's session launcher: hands the New session screen's request to the one session service
// (app/wiring/session_service.h), which plans, records, runs (MuJoCo, or the exoskeleton over
// CAN) and stores it exactly as the CLI's `session run` does.

#include <memory>
#include <string>
#include <vector>

#include "core/gait/reference_gait.h"
#include "core/sim/mujoco_handles.h"
#include "ui/session/live_session.h"

namespace exo::gui {

/// Starts sessions on database `db_file`. Thread-safe: each start opens its own connection
/// (the New session screen starts from a worker so that connecting to the drives does not
/// block the UI). The constructor loads the model (throws std::runtime_error naming the file).
class GuiSessionLauncher final : public ui::SessionLauncher {
 public:
  /// `hw_config`: the drives' configuration file (resources/hw/exo_drives.json).
  GuiSessionLauncher(std::string db_file, std::shared_ptr<const ReferenceGait> gait,
                     std::string hw_config = DefaultHwConfigPath());

  /// The shipped model (the one every simulated session loads), for the live view; hardware
  /// sessions are drawn with it from the measured state.
  const mjModel* viewModel() const override { return view_model_.get(); }
  std::vector<std::string> controllerNames() const override;
  std::string hardwareUnavailableReason() const override;
  std::unique_ptr<ui::LiveSession> start(const ui::SessionRequest& request) override;

  static std::string DefaultHwConfigPath();

 private:
  std::string db_file_;
  std::shared_ptr<const ReferenceGait> gait_;
  std::string hw_config_;
  MjModelPtr view_model_;
};

}  // namespace exo::gui
