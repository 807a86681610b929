#pragma once
// Streams a running session into the database (DESIGN.md "Threading": loop -> database).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "core/session/sample_sink.h"
#include "database/database.h"
#include "database/records.h"
#include "database/sample_repository.h"
#include "database/session_repository.h"
#include "database/spsc_ring.h"

namespace exo {

/// Event code (type kFault) of the event the recorder writes when its queue overflowed.
inline constexpr int32_t kRecorderOverflowCode = 0x7E01;

/// Recorder settings.
struct RecorderOptions {
  std::size_t sample_capacity = 800;  ///< queued samples: 8 s at 100 Hz
  std::size_t event_capacity = 256;   ///< queued events
  /// Longest time between commits, (0, 250] ms: a killed process loses at most this much (plus
  /// the transaction in flight). The writer also commits early when a queue is half full.
  std::chrono::milliseconds commit_interval{100};
  DatabaseOptions database;  ///< for the recorder's own connection
};

/// What a recorder stored and what it could not.
struct RecorderStats {
  int64_t samples_written = 0;
  int64_t events_written = 0;   ///< including the recorder's own overflow events
  int64_t dropped_samples = 0;  ///< queue full, or a write that failed for good
  int64_t dropped_events = 0;
  std::string last_error;  ///< last write error of the writer thread, "" if none
};

/// SampleSink that records one session into an SQLite file. The control thread pushes samples
/// and events into bounded queues (wait-free, no allocation, no throwing); a writer thread with
/// its own connection commits them in batched transactions at least every commit_interval.
/// A full queue drops the value, counts it (overflow_count()) and the writer records an event
/// (kFault, kRecorderOverflowCode) in the session; Finish() stores the totals in the session.
/// Samples are numbered by tick as pushed, so the stored ticks show where any were dropped.
///
/// Threads: PushSample/PushEvent from one producer thread (the control loop); the other methods
/// from the owning thread. The owner calls Finish() after the control loop has stopped pushing.
class SqliteRecorder final : public SampleSink {
 public:
  /// Opens its own connection to `path`, marks the planned session `session_id` running (run
  /// by `who`, holding its run lock, see session_run_lock.h) and starts the writer thread.
  /// Throws DatabaseError (file, session not planned, options out of range).
  SqliteRecorder(const std::string& path, int64_t session_id, std::string who,
                 const RecorderOptions& options = {});
  /// Finishes with status aborted if Finish() was not called (errors go to stderr).
  ~SqliteRecorder() override;
  SqliteRecorder(const SqliteRecorder&) = delete;
  SqliteRecorder& operator=(const SqliteRecorder&) = delete;

  /// Producer thread. Wait-free. False when the queue is full (counted) or after Finish().
  bool PushSample(const Sample& sample) noexcept override;
  /// Producer thread. Wait-free. False when the queue is full (counted) or after Finish().
  bool PushEvent(const SessionEvent& event) noexcept override;

  /// Stops the writer after it wrote everything queued, then marks the session `status`
  /// (completed, fell or aborted; `reason` goes into the audit row) with the dropped counts, and
  /// releases the run lock. Samples that could not be written for good are counted as dropped
  /// and named in the audit row. Throws DatabaseError when the session cannot be marked (it
  /// then stays 'running' until the next open marks it interrupted) or if already finished.
  RecorderStats Finish(SessionStatus status, std::string_view reason = {});

  /// Any thread: samples plus events dropped so far.
  uint64_t overflow_count() const noexcept { return dropped_samples() + dropped_events(); }
  /// Any thread: samples dropped so far because the queue was full.
  uint64_t dropped_samples() const noexcept {
    return dropped_samples_.load(std::memory_order_relaxed);
  }
  /// Any thread: events dropped so far because the queue was full.
  uint64_t dropped_events() const noexcept {
    return dropped_events_.load(std::memory_order_relaxed);
  }
  /// Any thread: samples committed so far.
  uint64_t samples_written() const noexcept {
    return samples_written_.load(std::memory_order_relaxed);
  }
  /// Any thread: the writer's last error ("" while healthy). The writer retries a failed batch
  /// at the next commit; meanwhile the queue may fill and overflow (counted).
  std::string writer_error() const;
  /// The recorded session.
  int64_t session_id() const noexcept { return session_id_; }

 private:
  struct TickedSample {
    int64_t tick;
    Sample sample;
  };

  void WriterLoop();
  // pops what is queued (unless a failed batch is pending) and commits it; false on failure
  bool WriteBatch();
  bool QueuesEmpty() const noexcept;

  const int64_t session_id_;
  const std::string who_;
  const RecorderOptions options_;
  std::unique_ptr<Database> db_;  // used by the writer thread, then by Finish() after the join
  std::unique_ptr<SampleRepository> samples_repo_;
  SessionRunLock run_lock_;

  SpscRing<TickedSample> samples_;
  SpscRing<SessionEvent> events_;
  int64_t next_tick_ = 0;  // producer only
  std::atomic<bool> closed_{false};
  std::atomic<uint64_t> dropped_samples_{0};
  std::atomic<uint64_t> dropped_events_{0};
  std::atomic<uint64_t> samples_written_{0};

  // writer thread state
  std::vector<TickedSample> pending_samples_;
  std::vector<SessionEvent> pending_events_;
  uint64_t reported_dropped_samples_ = 0;
  uint64_t reported_dropped_events_ = 0;
  uint64_t pending_reported_samples_ = 0;
  uint64_t pending_reported_events_ = 0;
  double last_time_s_ = 0;
  int64_t events_written_ = 0;

  mutable std::mutex mutex_;  // guards stop_, error_
  std::condition_variable wake_;
  bool stop_ = false;
  std::string error_;
  bool finished_ = false;
  std::thread writer_;
};

}  // namespace exo
