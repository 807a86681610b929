#include "core/metrics/force_response.h"

namespace exo {

void ForceResponseDetector::Open(const Sample& s, bool perturbed) noexcept {
  open_ = true;
  current_ = ForceResponse{};
  current_.start_s = s.time_s;
  current_.peak_n = s.force_n;
  current_.peak_time_s = s.time_s;
  current_.perturbed = perturbed;
  current_.leg = s.force_leg;
}

std::optional<ForceResponse> ForceResponseDetector::Push(const Sample& s) noexcept {
  const bool perturbed = (s.flags & kSamplePerturbed) != 0;
  const bool perturbation_starts = perturbed && !(has_prev_ && prev_perturbed_);
  const double f = s.force_n;
  const double threshold = options_.threshold_n;
  std::optional<ForceResponse> closed;

  if (open_ && perturbation_starts) {
    // a new perturbation interrupts the response to the previous one
    closed = current_;
    closed->settle_s = prev_time_ - closed->start_s;
    closed->settle_after_peak_s = prev_time_ - closed->peak_time_s;
    open_ = false;
  }
  if (!open_) {
    const bool force_starts = options_.trigger == ForceEpisodeTrigger::kPerturbationOrForce &&
                              f >= threshold && !(has_prev_ && prev_force_ >= threshold);
    if (perturbation_starts || force_starts) {
      Open(s, perturbation_starts);
    }
  } else {
    const double dt = s.time_s - prev_time_;
    if (!perturbed && f < threshold) {
      // settled: end at the interpolated threshold crossing when the force was above it before
      double end = s.time_s;
      double f_end = f;
      if (prev_force_ >= threshold && prev_force_ > f) {
        end = prev_time_ + dt * (prev_force_ - threshold) / (prev_force_ - f);
        f_end = threshold;
      }
      current_.impulse_ns += 0.5 * (prev_force_ + f_end) * (end - prev_time_);
      current_.settle_s = end - current_.start_s;
      current_.settle_after_peak_s = end - current_.peak_time_s;
      current_.settled = true;
      closed = current_;
      open_ = false;
    } else {
      current_.impulse_ns += 0.5 * (prev_force_ + f) * dt;
      if (f > current_.peak_n) {
        current_.peak_n = f;
        current_.peak_time_s = s.time_s;
        current_.leg = s.force_leg;
      }
    }
  }
  has_prev_ = true;
  prev_perturbed_ = perturbed;
  prev_time_ = s.time_s;
  prev_force_ = f;
  return closed;
}

std::optional<ForceResponse> ForceResponseDetector::OpenEpisode() const noexcept {
  if (!open_) {
    return std::nullopt;
  }
  ForceResponse r = current_;
  r.settle_s = prev_time_ - r.start_s;
  r.settle_after_peak_s = prev_time_ - r.peak_time_s;
  return r;
}

}  // namespace exo
