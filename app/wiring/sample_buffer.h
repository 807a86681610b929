#pragma once
// An in-memory SampleSink with storage reserved up front (evaluation, tests).

#include <vector>

#include "core/session/sample_sink.h"

namespace exo::app {

/// Keeps up to `capacity` samples and events; beyond that Push* return false (the runner
/// counts them as overflows). Control thread pushes; read after the session.
class SampleBuffer final : public SampleSink {
 public:
  explicit SampleBuffer(std::size_t capacity) {
    samples_.reserve(capacity);
    events_.reserve(capacity / 10 + 16);
  }
  bool PushSample(const Sample& s) noexcept override {
    if (samples_.size() == samples_.capacity()) return false;
    samples_.push_back(s);
    return true;
  }
  bool PushEvent(const SessionEvent& e) noexcept override {
    if (events_.size() == events_.capacity()) return false;
    events_.push_back(e);
    return true;
  }
  std::vector<Sample>& Samples() { return samples_; }
  const std::vector<SessionEvent>& Events() const { return events_; }

 private:
  std::vector<Sample> samples_;
  std::vector<SessionEvent> events_;
};

}  // namespace exo::app
