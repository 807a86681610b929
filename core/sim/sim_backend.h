#pragma once
// The MuJoCo simulation as a session backend.

#include <memory>
#include <mutex>
#include <vector>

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
  /// The simulation. Control thread only while a session runs (other threads: CopyQpos).
  const ExoSimulation& Simulation() const { return *sim_; }
  /// Any thread: copies the generalized positions of the last completed tick (Model()->nq
  /// values) under a short lock, for a renderer on another thread (DESIGN.md "Rendering").
  void CopyQpos(double* out) const;
  /// The model, immutable while the backend lives: renderers may read it from any thread.
  const mjModel* Model() const { return sim_->Model(); }

 private:
  std::unique_ptr<ExoSimulation> sim_;
  JointTargets hold_;
  bool holding_ = false;
  uint32_t ends_seen_ = 0;  ///< InteractionForceModel::EndedCount() at the last TakeEvents
  std::size_t pending_fired_ = 0;
  mutable std::mutex qpos_mutex_;
  std::vector<double> qpos_;
  void PublishQpos();
};

}  // namespace exo
