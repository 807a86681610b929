#pragma once
// In-memory CAN bus with virtual time for deterministic tests of bus logic: every frame a
// participant sends reaches all others at once; Step() advances the clock and polls.

#include <chrono>
#include <functional>
#include <vector>

#include "core/hw/can_frame.h"

namespace exo::hw::test {

class MemoryBus final : public CanFrameSink {
 public:
  explicit MemoryBus(std::vector<CanParticipant*> participants)
      : participants_(std::move(participants)),
        muted_(participants_.size(), false),
        now_(BusClock::now()) {}

  void Start() {
    for (std::size_t i = 0; i < participants_.size(); ++i) {
      sender_ = i;
      participants_[i]->OnStart(now_, *this);
    }
    Deliver();
  }
  /// Advances time by `dt` and polls every participant that is not muted.
  void Step(std::chrono::microseconds dt = std::chrono::milliseconds(1)) {
    now_ += dt;
    for (std::size_t i = 0; i < participants_.size(); ++i) {
      if (muted_[i]) {
        continue;
      }
      sender_ = i;
      participants_[i]->Poll(now_, *this);
    }
    Deliver();
  }
  void RunFor(std::chrono::milliseconds d) {
    const BusTime end = now_ + d;
    while (now_ < end) {
      Step();
    }
  }
  /// Steps until `done()` or `limit` of virtual time; returns done().
  bool RunUntil(const std::function<bool()>& done, std::chrono::milliseconds limit) {
    const BusTime end = now_ + limit;
    while (now_ < end) {
      Step();
      if (done()) {
        return true;
      }
    }
    return done();
  }
  /// A muted participant is neither polled nor receives nor sends: a crashed node.
  void Mute(std::size_t participant, bool muted = true) { muted_[participant] = muted; }

  bool Send(const CanFrame& f) noexcept override {
    if (muted_[sender_]) {
      return false;
    }
    pending_.push_back({f, sender_});
    log_.push_back(f);
    return true;
  }
  BusTime now() const { return now_; }
  const std::vector<CanFrame>& log() const { return log_; }
  void ClearLog() { log_.clear(); }

 private:
  struct Item {
    CanFrame frame;
    std::size_t sender;
  };
  void Deliver() {
    for (std::size_t k = 0; k < pending_.size(); ++k) {
      const Item item = pending_[k];
      for (std::size_t i = 0; i < participants_.size(); ++i) {
        if (i == item.sender || muted_[i]) {
          continue;
        }
        sender_ = i;
        participants_[i]->OnFrame(item.frame, now_, *this);
      }
    }
    pending_.clear();
  }

  std::vector<CanParticipant*> participants_;
  std::vector<bool> muted_;
  BusTime now_;
  std::size_t sender_ = 0;
  std::vector<Item> pending_;
  std::vector<CanFrame> log_;
};

}  // namespace exo::hw::test
