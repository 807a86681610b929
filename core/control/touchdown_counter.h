#pragma once
// Right-foot touchdowns, the model's own gait cycles, from a per-tick "foot loaded" signal.

namespace exo {

/// Counts a touchdown when the foot becomes loaded after it was unloaded for at least
/// `min_swing_s`. A plain edge count would also count contact chatter: a foot that bounces or
/// rocks on its edge drops and regains contact within one or two ticks, many times per stance.
/// A human swing phase lasts about 0.4 s, so the default 0.15 s keeps every real step.
/// Used by both backends, on the control thread; no allocation.
class TouchdownCounter {
 public:
  explicit TouchdownCounter(double min_swing_s = 0.15) : min_swing_s_(min_swing_s) {}

  /// Starts again with no touchdown; the foot counts as loaded (standing at the start).
  void Reset() {
    count_ = 0;
    unloaded_since_s_ = -1;
  }

  /// One sample: whether the foot is loaded at time t_s (s, non-decreasing).
  void Update(bool loaded, double t_s) {
    if (!loaded) {
      if (unloaded_since_s_ < 0) unloaded_since_s_ = t_s;
      return;
    }
    if (unloaded_since_s_ >= 0 && t_s - unloaded_since_s_ >= min_swing_s_) ++count_;
    unloaded_since_s_ = -1;
  }

  /// Touchdowns since Reset.
  int Count() const { return count_; }

 private:
  double min_swing_s_;
  int count_ = 0;
  double unloaded_since_s_ = -1;  ///< when the foot left the ground; < 0 while loaded
};

}  // namespace exo
