#pragma once
// Where the control loop streams a session's record (DESIGN.md "Threading": loop -> database).

#include "core/metrics/sample.h"
#include "core/session/session_event.h"

namespace exo {

/// Receives samples and events from the control thread. Implementations (the SQLite recorder,
/// an in-memory buffer in tests) must make Push* wait-free for the caller: no blocking, no
/// allocation, no throwing. A full queue is counted and reported by the implementation.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  /// Control thread. Returns false if the sample could not be queued (counted as an overflow).
  virtual bool PushSample(const Sample& sample) noexcept = 0;
  /// Control thread. Returns false if the event could not be queued (counted as an overflow).
  virtual bool PushEvent(const SessionEvent& event) noexcept = 0;
};

}  // namespace exo
