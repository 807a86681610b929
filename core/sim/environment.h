#pragma once
// The reinforcement-learning view of a simulation (used by core/learn's TRPO).

#include <cstddef>
#include <cstdint>

namespace exo {

/// Result of one control step.
struct StepResult {
  double reward = 0;        ///< weighted reward of the step
  bool terminated = false;  ///< the episode ended in a terminal state (a fall): no bootstrap
  bool truncated = false;   ///< time limit reached: bootstrap from the value of the observation
};

/// An episodic environment with a fixed-size float observation and action. One instance is
/// used by one thread at a time; trainers make one instance per rollout worker.
class Environment {
 public:
  virtual ~Environment() = default;
  /// Length of the observation vector.
  virtual std::size_t ObservationSize() const = 0;
  /// Length of the action vector.
  virtual std::size_t ActionSize() const = 0;
  /// Starts an episode deterministically from `seed`; writes the first observation.
  virtual void Reset(uint64_t seed, float* observation) = 0;
  /// Applies `action` for one control step; writes the next observation. After a terminated or
  /// truncated step the caller must Reset before stepping again.
  virtual StepResult Step(const float* action, float* observation) = 0;
};

}  // namespace exo
