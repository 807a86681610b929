#pragma once
// Bounded, mutex-guarded queue of SessionEvents from the bus I/O thread to whoever drains it
// (the control loop's backend, a CLI). Storage is allocated once; Push and Take never
// allocate; a full queue drops the new event and counts it.

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

#include "core/session/session_event.h"

namespace exo::hw {

class EventQueue {
 public:
  explicit EventQueue(std::size_t capacity = 256) : ring_(capacity) {}

  /// Any thread. False (and counted) if the queue is full.
  bool Push(const SessionEvent& e) noexcept {
    std::lock_guard lock(mutex_);
    if (size_ == ring_.size()) {
      ++overflows_;
      return false;
    }
    ring_[(head_ + size_) % ring_.size()] = e;
    ++size_;
    return true;
  }
  /// Any thread. Moves up to `max` oldest events into `out`; returns how many.
  std::size_t Take(SessionEvent* out, std::size_t max) noexcept {
    std::lock_guard lock(mutex_);
    std::size_t n = 0;
    for (; n < max && size_ > 0; ++n) {
      out[n] = ring_[head_];
      head_ = (head_ + 1) % ring_.size();
      --size_;
    }
    return n;
  }
  uint64_t overflows() const {
    std::lock_guard lock(mutex_);
    return overflows_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<SessionEvent> ring_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  uint64_t overflows_ = 0;
};

}  // namespace exo::hw
