#include "database/sqlite_recorder.h"

#include <cstdio>
#include <exception>

namespace exo {

namespace {

// how often the sleeping writer looks at the queues' fill level
constexpr std::chrono::milliseconds kPollSlice{10};
constexpr std::chrono::milliseconds kMaxCommitInterval{250};

const RecorderOptions& CheckOptions(const RecorderOptions& options) {
  if (options.sample_capacity < 1 || options.event_capacity < 1) {
    throw ValidationError("sample_capacity",
                          "recorder queue capacities must be at least 1 (" +
                              std::to_string(options.sample_capacity) + " samples, " +
                              std::to_string(options.event_capacity) + " events given)");
  }
  if (options.commit_interval.count() <= 0 || options.commit_interval > kMaxCommitInterval) {
    throw ValidationError("commit_interval", "recorder commit_interval = " +
                                                 std::to_string(options.commit_interval.count()) +
                                                 " ms is outside (0, 250] ms");
  }
  return options;
}

}  // namespace

SqliteRecorder::SqliteRecorder(const std::string& path, int64_t session_id, std::string who,
                               const RecorderOptions& options)
    : session_id_(session_id),
      who_(std::move(who)),
      options_(CheckOptions(options)),
      db_(std::make_unique<Database>(path, options.database)),
      samples_repo_(std::make_unique<SampleRepository>(*db_)),
      samples_(options.sample_capacity),
      events_(options.event_capacity) {
  pending_samples_.reserve(options.sample_capacity);
  pending_events_.reserve(options.event_capacity + 1);
  run_lock_ = SessionRepository(*db_).MarkRunning(session_id_, who_);
  writer_ = std::thread([this] { WriterLoop(); });
}

SqliteRecorder::~SqliteRecorder() {
  if (finished_) {
    return;
  }
  try {
    Finish(SessionStatus::kAborted, "recorder closed without Finish");
  } catch (const std::exception& e) {
    // a destructor cannot throw; the session stays 'running' and is found interrupted later
    std::fprintf(stderr, "SqliteRecorder: session %lld: %s\n", static_cast<long long>(session_id_),
                 e.what());
  }
  if (writer_.joinable()) {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    writer_.join();
  }
}

bool SqliteRecorder::PushSample(const Sample& sample) noexcept {
  const int64_t tick = next_tick_++;
  if (closed_.load(std::memory_order_acquire) || !samples_.TryPush({tick, sample})) {
    dropped_samples_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  return true;
}

bool SqliteRecorder::PushEvent(const SessionEvent& event) noexcept {
  if (closed_.load(std::memory_order_acquire) || !events_.TryPush(event)) {
    dropped_events_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  return true;
}

std::string SqliteRecorder::writer_error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

bool SqliteRecorder::QueuesEmpty() const noexcept {
  return samples_.SizeApprox() == 0 && events_.SizeApprox() == 0 && pending_samples_.empty() &&
         pending_events_.empty();
}

void SqliteRecorder::WriterLoop() {
  using Clock = std::chrono::steady_clock;
  auto deadline = Clock::now() + options_.commit_interval;
  for (;;) {
    bool stopping = false;
    {
      std::unique_lock lock(mutex_);
      const auto wake = std::min(deadline, Clock::now() + kPollSlice);
      wake_.wait_until(lock, wake, [this] { return stop_; });
      stopping = stop_;
    }
    const bool half_full = samples_.SizeApprox() * 2 >= samples_.capacity() ||
                           events_.SizeApprox() * 2 >= events_.capacity();
    if (!stopping && !half_full && Clock::now() < deadline) {
      continue;
    }
    deadline = Clock::now() + options_.commit_interval;
    const bool ok = WriteBatch();
    if (stopping) {
      // drain what is left; on a failure Finish() retries once on its own thread
      while (ok && !QueuesEmpty() && WriteBatch()) {
      }
      return;
    }
  }
}

bool SqliteRecorder::WriteBatch() {
  if (pending_samples_.empty() && pending_events_.empty()) {
    TickedSample s;
    while (pending_samples_.size() < samples_.capacity() && samples_.TryPop(s)) {
      pending_samples_.push_back(s);
      last_time_s_ = s.sample.time_s;
    }
    SessionEvent e;
    while (pending_events_.size() < events_.capacity() && events_.TryPop(e)) {
      pending_events_.push_back(e);
    }
    // report new overflows with the batch, so the record says when they happened
    pending_reported_samples_ = dropped_samples_.load(std::memory_order_relaxed);
    pending_reported_events_ = dropped_events_.load(std::memory_order_relaxed);
    if (pending_reported_samples_ != reported_dropped_samples_ ||
        pending_reported_events_ != reported_dropped_events_) {
      char text[96];
      std::snprintf(text, sizeof text,
                    "recorder queue full: %llu samples, %llu events dropped so far",
                    static_cast<unsigned long long>(pending_reported_samples_),
                    static_cast<unsigned long long>(pending_reported_events_));
      pending_events_.push_back(SessionEvent::Make(last_time_s_, EventType::kFault, text,
                                                   kRecorderOverflowCode,
                                                   static_cast<double>(pending_reported_samples_)));
    }
  }
  if (pending_samples_.empty() && pending_events_.empty()) {
    return true;
  }
  try {
    Transaction tx(*db_);
    for (const TickedSample& s : pending_samples_) {
      samples_repo_->AppendSample(session_id_, s.tick, s.sample);
    }
    for (const SessionEvent& e : pending_events_) {
      samples_repo_->AppendEvent(session_id_, e);
    }
    tx.Commit();
  } catch (const std::exception& e) {
    // keep the batch and retry at the next commit; the queues overflow meanwhile (counted)
    std::lock_guard lock(mutex_);
    error_ = e.what();
    return false;
  }
  samples_written_.fetch_add(pending_samples_.size(), std::memory_order_relaxed);
  events_written_ += static_cast<int64_t>(pending_events_.size());
  reported_dropped_samples_ = pending_reported_samples_;
  reported_dropped_events_ = pending_reported_events_;
  pending_samples_.clear();
  pending_events_.clear();
  return true;
}

RecorderStats SqliteRecorder::Finish(SessionStatus status, std::string_view reason) {
  if (finished_) {
    throw DatabaseError("session " + std::to_string(session_id_) +
                        ": the recorder was already finished");
  }
  if (status != SessionStatus::kCompleted && status != SessionStatus::kFell &&
      status != SessionStatus::kAborted) {
    throw DatabaseError("session " + std::to_string(session_id_) +
                        ": a recorder finishes a session as completed, fell or aborted, not " +
                        std::string(SessionStatusName(status)));
  }
  finished_ = true;
  closed_.store(true, std::memory_order_release);
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  writer_.join();

  // the writer has gone: its connection and state are ours now
  bool ok = QueuesEmpty();
  for (int attempt = 0; attempt < 3 && !ok; ++attempt) {
    ok = WriteBatch() && QueuesEmpty();
  }
  RecorderStats stats;
  std::string note(reason);
  int64_t lost = 0;
  int64_t lost_events = 0;
  if (!ok) {
    TickedSample s;
    while (samples_.TryPop(s)) {
      ++lost;
    }
    SessionEvent e;
    while (events_.TryPop(e)) {
      ++lost_events;
    }
    lost += static_cast<int64_t>(pending_samples_.size());
    lost_events += static_cast<int64_t>(pending_events_.size());
    pending_samples_.clear();
    pending_events_.clear();
    note += std::string(note.empty() ? "" : "; ") + std::to_string(lost) + " samples and " +
            std::to_string(lost_events) + " events could not be written: " + writer_error();
  }
  stats.samples_written = static_cast<int64_t>(samples_written());
  stats.events_written = events_written_;
  stats.dropped_samples = static_cast<int64_t>(dropped_samples()) + lost;
  stats.dropped_events = static_cast<int64_t>(dropped_events()) + lost_events;
  stats.last_error = writer_error();
  SessionRepository(*db_).Finish(session_id_, status, who_, note, stats.dropped_samples,
                                 stats.dropped_events);
  run_lock_.Release();
  return stats;
}

}  // namespace exo
