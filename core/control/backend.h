#pragma once
// The system a session runs against: MuJoCo (core/sim SimBackend) or the exoskeleton over CAN
// (core/hw CanBackend). Chosen at run time; no #ifdef (DESIGN.md "Hardware behind an interface").

#include <cstddef>
#include <string_view>

#include "core/control/robot_state.h"
#include "core/control/safety_supervisor.h"
#include "core/session/session_event.h"

namespace exo {

/// Result of a backend call on the control thread.
enum class BackendStatus { kOk, kFallen, kFault, kNonFinite };

/// A backend. Read/Apply/TakeEvents/Hold run on the control thread only: they never allocate,
/// throw or block beyond the control period.
class Backend {
 public:
  virtual ~Backend() = default;
  /// "simulation" or "hardware".
  virtual std::string_view Name() const = 0;
  /// Control period, s.
  virtual double ControlPeriod() const = 0;
  /// True when Apply advances time itself (simulation: as fast as possible in batch mode).
  virtual bool SimulatesTime() const = 0;
  /// Latest measured state.
  virtual BackendStatus Read(RobotState* state) noexcept = 0;
  /// Sends the command of this tick (simulation: steps the physics one control period).
  virtual BackendStatus Apply(const JointTargets& targets) noexcept = 0;
  /// Safe reaction: hold the current position (hardware: CiA 402 quick stop).
  virtual void Hold() noexcept = 0;
  /// Health of the link to the hardware (simulation: always healthy).
  virtual BackendHealth Health() const noexcept { return {}; }
  /// Moves up to `max` events raised since the last call (perturbations, faults) into `out`.
  virtual std::size_t TakeEvents(SessionEvent* out, std::size_t max) noexcept = 0;
};

}  // namespace exo
