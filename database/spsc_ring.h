#pragma once
// Bounded single-producer single-consumer queue (DESIGN.md "Threading": loop -> database).

#include <atomic>
#include <cstddef>
#include <memory>
#include <type_traits>

namespace exo {

/// Fixed-capacity ring buffer for one producer thread and one consumer thread. TryPush and
/// TryPop are wait-free, never allocate and never throw; the storage is allocated once by the
/// constructor. T must be trivially copyable (samples, events).
template <typename T>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>, "SpscRing holds trivially copyable values");

 public:
  /// Any thread, before the producer and consumer start. capacity >= 1.
  explicit SpscRing(std::size_t capacity)
      : capacity_(capacity < 1 ? 1 : capacity), slots_(std::make_unique<T[]>(capacity_)) {}
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  /// Producer thread. Returns false, changing nothing, when the ring is full.
  bool TryPush(const T& value) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_.load(std::memory_order_acquire) >= capacity_) {
      return false;
    }
    slots_[tail % capacity_] = value;
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Consumer thread. Returns false when the ring is empty.
  bool TryPop(T& out) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) {
      return false;
    }
    out = slots_[head % capacity_];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Any thread: number of queued values (exact when neither side is active).
  std::size_t SizeApprox() const noexcept {
    return tail_.load(std::memory_order_acquire) - head_.load(std::memory_order_acquire);
  }
  std::size_t capacity() const noexcept { return capacity_; }

 private:
  const std::size_t capacity_;
  std::unique_ptr<T[]> slots_;
  alignas(64) std::atomic<std::size_t> head_{0};  // next slot to pop, written by the consumer
  alignas(64) std::atomic<std::size_t> tail_{0};  // next slot to push, written by the producer
};

}  // namespace exo
