#pragma once
// Position control's trajectory of the four exoskeleton joints over the reference phase (paper
// §6.2: "the trajectory for position control was based on the physiological gait trajectory
// obtained when training the BDMG"): the BDMG's own unperturbed walk on flat ground,
// phase-averaged (`exobalance-lab learned-gait`, resources/gait/learned_exo_gait.json).

#include <array>
#include <string>
#include <vector>

#include "core/gait/joints.h"

namespace exo {

/// Angles (rad) and velocities (rad/s) of the exo joints, ExoJoint order, model convention.
using ExoJointValues = std::array<double, kExoJointCount>;

/// A periodic exo-joint trajectory sampled at `bins` equally spaced phases (bin k at phase
/// k / bins), linearly interpolated in between. Immutable after construction: any number of
/// threads may call At() at once. At() never allocates or throws (the control tick).
class ExoTrajectory {
 public:
  /// Throws std::invalid_argument when there are fewer than 8 bins, q and qd differ in length,
  /// or a value is not finite.
  ExoTrajectory(std::vector<ExoJointValues> q, std::vector<ExoJointValues> qd,
                std::string provenance);

  /// Reads the JSON format Save() writes. Throws std::runtime_error naming the file and the
  /// field that is missing or wrong.
  static ExoTrajectory Load(const std::string& path);
  /// Writes {"format": 1, "provenance": ..., "bins": N, "joints": [...], "q": [[4]...],
  /// "qd": [[4]...]}. Throws std::runtime_error if the file cannot be written.
  void Save(const std::string& path) const;

  /// Angles and velocities at `phase` (any real; wrapped into [0, 1)).
  void At(double phase, ExoJointValues* q, ExoJointValues* qd) const noexcept;

  std::size_t Bins() const { return q_.size(); }
  /// Where the trajectory comes from (policy file, command, seeds, episodes).
  const std::string& Provenance() const { return provenance_; }

 private:
  std::vector<ExoJointValues> q_, qd_;
  std::string provenance_;
};

/// Phase-averages a walk into an ExoTrajectory: each sample's angles go into the bin of its
/// phase. One thread.
class ExoTrajectoryBuilder {
 public:
  /// Throws std::invalid_argument unless bins >= 8.
  explicit ExoTrajectoryBuilder(std::size_t bins);
  /// Adds one sample at `phase` (wrapped into [0, 1)).
  void Add(double phase, const ExoJointValues& q);
  /// Samples in the emptiest bin.
  std::size_t FewestSamples() const;
  /// The per-bin mean angles (bin k at phase (k + ½) / bins, resampled to k / bins) and their
  /// velocities by central differences along the phase, for a gait cycle of
  /// `cycle_duration_s`. Throws std::runtime_error if a bin has no sample.
  ExoTrajectory Build(std::string provenance, double cycle_duration_s) const;

 private:
  std::vector<ExoJointValues> q_sum_;
  std::vector<std::size_t> count_;
};

}  // namespace exo
