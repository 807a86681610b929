#pragma once
// The GUI's session launcher: plans the session in the database and runs it in MuJoCo through
// the SessionRunner on its own thread, recording into SQLite (DESIGN.md "A session, as data").

#include <memory>
#include <string>
#include <vector>

#include "core/gait/reference_gait.h"
#include "ui/session/live_session.h"

namespace exo::gui {

/// Starts simulated sessions on database `db_file`. Hardware sessions are refused with a
/// message until a CAN backend is wired in. Thread-safe (each start opens its own connection).
class SimulationLauncher final : public ui::SessionLauncher {
 public:
  SimulationLauncher(std::string db_file, std::shared_ptr<const ReferenceGait> gait);

  std::vector<std::string> controllerNames() const override;
  std::string hardwareUnavailableReason() const override;
  std::unique_ptr<ui::LiveSession> start(const ui::SessionRequest& request) override;

 private:
  std::string db_file_;
  std::shared_ptr<const ReferenceGait> gait_;
};

}  // namespace exo::gui
