#pragma once
// The GUI's session launcher: plans the session in the database and runs it in MuJoCo through
// the SessionRunner on its own thread, recording into SQLite (DESIGN.md "A session, as data").

#include <memory>
#include <string>
#include <vector>

#include "core/gait/reference_gait.h"
#include "core/sim/mujoco_handles.h"
#include "ui/session/live_session.h"

namespace exo::gui {

/// Starts simulated sessions on database `db_file`. Hardware sessions are refused with a
/// message until a CAN backend is wired in. Thread-safe (each start opens its own connection).
/// The constructor loads the model (throws std::runtime_error naming the file).
class SimulationLauncher final : public ui::SessionLauncher {
 public:
  SimulationLauncher(std::string db_file, std::shared_ptr<const ReferenceGait> gait);

  /// The shipped model (the one every simulated session loads), for the live view.
  const mjModel* viewModel() const override { return view_model_.get(); }
  std::vector<std::string> controllerNames() const override;
  std::string hardwareUnavailableReason() const override;
  std::unique_ptr<ui::LiveSession> start(const ui::SessionRequest& request) override;

 private:
  std::string db_file_;
  std::shared_ptr<const ReferenceGait> gait_;
  MjModelPtr view_model_;
};

}  // namespace exo::gui
