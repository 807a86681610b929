#pragma once
// The MuJoCo simulation as a session backend.

#include <memory>

#include "core/control/backend.h"
#include "core/sim/exo_simulation.h"

namespace exo {

/// Wraps an ExoSimulation for the SessionRunner. Control thread only, after construction.
class SimBackend final : public Backend {
 public:
  /// Resets `sim` at `start_phase` (reference-state initialisation); install a protocol on
  /// `sim` (SetProtocol) before.
  SimBackend(std::unique_ptr<ExoSimulation> sim, double start_phase);
  std::string_view Name() const override { return "simulation"; }
  double ControlPeriod() const override { return sim_->Config().control_dt; }
  bool SimulatesTime() const override { return true; }
  BackendStatus Read(RobotState* state) noexcept override;
  BackendStatus Apply(const JointTargets& targets) noexcept override;
  void Hold() noexcept override;
  std::size_t TakeEvents(SessionEvent* out, std::size_t max) noexcept override;
  /// The simulation (for rendering: copy qpos under the runner's snapshot lock).
  const ExoSimulation& Simulation() const { return *sim_; }

 private:
  std::unique_ptr<ExoSimulation> sim_;
  JointTargets hold_;
  bool holding_ = false;
  bool interaction_was_active_ = false;
  std::size_t pending_fired_ = 0;
};

}  // namespace exo
