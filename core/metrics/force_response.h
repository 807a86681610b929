#pragma once
// Compliance response to perturbations (DESIGN.md "Compliance response"; paper §5.2, §6.2):
// after each perturbation, the peak interaction force, the time until it falls below 10 N and
// its impulse.

#include <cstdint>
#include <optional>

#include "core/metrics/sample.h"

namespace exo {

/// What opens a force episode.
enum class ForceEpisodeTrigger {
  kPerturbation,  ///< rising edge of kSamplePerturbed only (DESIGN.md: "after each perturbation")
  kPerturbationOrForce,  ///< also |F| rising to the threshold while no episode is open
};

struct ForceResponseOptions {
  double threshold_n = 10;  ///< f_min of §5.2: the response has settled when |F| < threshold
  ForceEpisodeTrigger trigger = ForceEpisodeTrigger::kPerturbation;
};

/// One episode. All times are session time (Sample::time_s), s.
///
/// Definitions. The episode starts at the first sample of the perturbation (or, with
/// kPerturbationOrForce, the first sample with |F| >= threshold). It settles at the first later
/// sample where no perturbation acts and |F| < threshold; if the force was >= threshold on the
/// sample before, the settle time is the linear interpolation of the threshold crossing between
/// the two samples, otherwise it is the settling sample's time (the force was already low when the
/// perturbation ended). The impulse integrates |F| over [start, settle] by trapezoids (with |F|
/// linearly interpolated to the crossing). A perturbation that starts before the previous episode
/// settled closes that one unsettled and opens a new one; so does the end of the session.
struct ForceResponse {
  double start_s = 0;      ///< episode start
  double peak_n = 0;       ///< max |F| over the episode
  double peak_time_s = 0;  ///< when the peak occurred
  double settle_s =
      0;  ///< time from start until |F| < threshold (duration up to the end if unsettled)
  double settle_after_peak_s = 0;  ///< time from the peak until |F| < threshold (same rule)
  double impulse_ns = 0;           ///< integral of |F| dt over the episode, N s
  bool settled = false;    ///< false: interrupted by a new perturbation or by the session end
  bool perturbed = false;  ///< the episode was opened by a perturbation (not by the force alone)
  ForceLeg leg = ForceLeg::kNone;  ///< segment carrying the force at the peak

  bool operator==(const ForceResponse&) const = default;
};

/// Streaming episode detector: fed every sample in time order, it returns each episode when it
/// closes. Fixed-size state; Push never allocates or throws (control thread safe).
class ForceResponseDetector {
 public:
  explicit ForceResponseDetector(ForceResponseOptions options = {}) : options_(options) {}

  /// Feeds one sample. Returns the episode that this sample closed: settled, or interrupted by a
  /// new perturbation starting at this sample (the new episode is then open).
  std::optional<ForceResponse> Push(const Sample& s) noexcept;
  /// The episode still open after the last sample, closed there as unsettled; nullopt if none.
  std::optional<ForceResponse> OpenEpisode() const noexcept;
  /// Options in use.
  const ForceResponseOptions& options() const { return options_; }

 private:
  void Open(const Sample& s, bool perturbed) noexcept;

  ForceResponseOptions options_;
  bool open_ = false;
  ForceResponse current_{};
  bool has_prev_ = false;
  bool prev_perturbed_ = false;
  double prev_time_ = 0;
  double prev_force_ = 0;
};

}  // namespace exo
