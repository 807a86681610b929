#include "core/control/safety_supervisor.h"

#include <algorithm>
#include <cmath>

namespace exo {

void SafetySupervisor::Reset() noexcept {
  have_last_ = false;
  overruns_in_row_ = 0;
  tick_ = 0;
  last_seen_.fill(-int64_t{limits_.event_quiet_ticks} - 1);  // as if last seen just before a quiet period
}

SafetyVerdict SafetySupervisor::Check(const RobotState& state, const BackendHealth& health,
                                      bool overrun, JointTargets* targets) noexcept {
  SafetyVerdict v;
  const auto decide = [&](SafetyReaction r, int code, const char* message) {
    if (r > v.reaction) {
      v.reaction = r;
      v.code = code;
      v.message = message;
    }
  };
  if (health.heartbeat_lost) decide(SafetyReaction::kStop, kSafetyHeartbeat, "a drive stopped answering (heartbeat lost): quick stop");
  if (health.emcy) decide(SafetyReaction::kStop, kSafetyEmcy, "a drive reported an emergency (EMCY): quick stop");
  if (health.bus_error) decide(SafetyReaction::kStop, kSafetyBus, "CAN bus error: quick stop");
  overruns_in_row_ = overrun ? overruns_in_row_ + 1 : 0;
  if (overruns_in_row_ >= limits_.max_consecutive_overruns) {
    decide(SafetyReaction::kStop, kSafetyOverrun, "the control loop missed its deadline repeatedly: stopped");
  }
  v.force_above_threshold = state.force_n > limits_.force_threshold_n;
  if (state.force_n > limits_.force_hold_n) {
    decide(SafetyReaction::kHold, kSafetyForceLimit, "interaction force above the wearer's limit: holding");
  } else if (v.force_above_threshold) {
    decide(SafetyReaction::kWarn, kSafetyForce, "interaction force above the safety threshold");
  }
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    const std::size_t j = kExoJointIndex[e];
    const JointSafetyLimits& l = limits_.joints[e];
    if (!std::isfinite(targets->q[j]) || !std::isfinite(targets->qd[j])) {
      decide(SafetyReaction::kHold, kSafetyNonFinite, "the controller produced an invalid command: holding");
      continue;
    }
    if (std::abs(state.qd[j]) > l.speed_max) {
      decide(SafetyReaction::kStop, kSafetySpeed, "a joint moved faster than its limit: stopped");
    }
    if (targets->q[j] < l.q_min || targets->q[j] > l.q_max) {
      targets->q[j] = std::clamp(targets->q[j], l.q_min, l.q_max);
      decide(SafetyReaction::kClamped, kSafetyRange, "a command outside the joint's range was limited");
    }
    if (have_last_) {
      const double step = targets->q[j] - last_[e];
      if (std::abs(step) > l.max_step) {
        targets->q[j] = last_[e] + std::copysign(l.max_step, step);
        decide(SafetyReaction::kClamped, kSafetyRate, "a command changed too fast and was rate-limited");
      }
    }
  }
  if (v.reaction >= SafetyReaction::kHold) {
    for (std::size_t j : kExoJointIndex) {
      targets->q[j] = state.q[j];
      targets->qd[j] = 0;
    }
  }
  for (std::size_t e = 0; e < kExoJointCount; ++e) last_[e] = targets->q[kExoJointIndex[e]];
  have_last_ = true;
  if (v.code != kSafetyOk) {
    v.onset = tick_ - last_seen_[v.code] > limits_.event_quiet_ticks;
    last_seen_[v.code] = tick_;
  }
  ++tick_;
  return v;
}

}  // namespace exo
