#pragma once
// Liveness of a running session across threads and processes. A session is 'running' in the
// database while some process holds its run lock; a session found 'running' whose lock nobody
// holds belongs to a process that died (kill -9, power cut, crash) and is marked 'interrupted'.
//
// The lock is an open-file-description lock (Linux F_OFD_SETLK) on byte `session_id` of the
// side file "<database file>-sessions.lock". The kernel releases it when the holder dies, and two
// holders in the same process conflict (unlike POSIX record locks). The side file is never
// removed; it is empty. It is a separate file because opening and closing the database file
// itself would drop SQLite's own POSIX locks.

#include <cstdint>
#include <string>

namespace exo {

/// Move-only RAII holder of one session's run lock. Any thread may create, move or destroy it.
class SessionRunLock {
 public:
  /// Not holding any lock.
  SessionRunLock() = default;
  /// Takes the lock of `session_id` for database file `db_file` (an absolute file name; empty
  /// for an in-memory database, where the lock is a no-op). Throws DatabaseError when another
  /// holder has it or the side file cannot be opened.
  SessionRunLock(const std::string& db_file, int64_t session_id);
  ~SessionRunLock();
  SessionRunLock(SessionRunLock&& other) noexcept;
  SessionRunLock& operator=(SessionRunLock&& other) noexcept;
  SessionRunLock(const SessionRunLock&) = delete;
  SessionRunLock& operator=(const SessionRunLock&) = delete;

  /// True when this object holds a lock.
  bool held() const noexcept { return fd_ >= 0; }
  /// Releases the lock now (idempotent).
  void Release() noexcept;

  /// True when some holder (this or another process) has the lock of `session_id`. False for an
  /// in-memory database or when the side file does not exist. Throws DatabaseError on an I/O
  /// error.
  static bool IsHeld(const std::string& db_file, int64_t session_id);
  /// Name of the side file of `db_file`.
  static std::string LockFileName(const std::string& db_file);

 private:
  int fd_ = -1;
};

}  // namespace exo
