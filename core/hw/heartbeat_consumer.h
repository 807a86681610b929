#pragma once
// Heartbeat consumer for one monitored node (CiA 301 §7.2.8.3.2.2): monitoring starts with
// the first heartbeat; a heartbeat overdue by more than the consumer time is a loss,
// reported once; the next heartbeat ends it. Pure.

#include <chrono>

#include "core/hw/can_frame.h"
#include "core/hw/nmt.h"

namespace exo::hw {

class HeartbeatConsumer {
 public:
  explicit HeartbeatConsumer(std::chrono::milliseconds timeout = std::chrono::milliseconds(250))
      : timeout_(timeout) {}

  /// Forgets the node (before a boot).
  void Reset() {
    seen_ = false;
    lost_ = false;
  }
  /// A heartbeat (not a boot-up) of the node arrived. Returns true if it ends a loss.
  bool OnHeartbeat(NmtState state, BusTime now) {
    const bool recovered = lost_;
    seen_ = true;
    lost_ = false;
    state_ = state;
    last_ = now;
    return recovered;
  }
  /// True once when the heartbeat becomes overdue.
  bool CheckLost(BusTime now) {
    if (!seen_ || lost_ || now - last_ <= timeout_) {
      return false;
    }
    lost_ = true;
    return true;
  }

  bool seen() const { return seen_; }
  bool lost() const { return lost_; }
  NmtState state() const { return state_; }
  BusTime last() const { return last_; }
  std::chrono::milliseconds timeout() const { return timeout_; }

 private:
  std::chrono::milliseconds timeout_;
  bool seen_ = false;
  bool lost_ = false;
  NmtState state_ = NmtState::kBootUp;
  BusTime last_{};
};

}  // namespace exo::hw
