#include "database/session_run_lock.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "database/database_error.h"

namespace exo {

namespace {

struct flock ByteOf(int64_t session_id, short type) {
  struct flock lock {};
  lock.l_type = type;
  lock.l_whence = SEEK_SET;
  lock.l_start = static_cast<off_t>(session_id);
  lock.l_len = 1;
  lock.l_pid = 0;  // required by F_OFD_*
  return lock;
}

[[noreturn]] void Fail(const std::string& file, const std::string& what, int error) {
  throw DatabaseError("session lock file " + file + ": " + what + ": " + std::strerror(error));
}

}  // namespace

std::string SessionRunLock::LockFileName(const std::string& db_file) {
  return db_file + "-sessions.lock";
}

SessionRunLock::SessionRunLock(const std::string& db_file, int64_t session_id) {
  if (db_file.empty()) {
    return;
  }
  const std::string file = LockFileName(db_file);
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    Fail(file, "open", errno);
  }
  struct flock lock = ByteOf(session_id, F_WRLCK);
  if (::fcntl(fd, F_OFD_SETLK, &lock) != 0) {
    const int error = errno;
    ::close(fd);
    if (error == EAGAIN || error == EACCES) {
      throw DatabaseError("session " + std::to_string(session_id) +
                          " is already being recorded by another recorder (lock " + file + ")");
    }
    Fail(file, "lock session " + std::to_string(session_id), error);
  }
  fd_ = fd;
}

SessionRunLock::~SessionRunLock() { Release(); }

SessionRunLock::SessionRunLock(SessionRunLock&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)) {}

SessionRunLock& SessionRunLock::operator=(SessionRunLock&& other) noexcept {
  if (this != &other) {
    Release();
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

void SessionRunLock::Release() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);  // closing the description releases its OFD locks
    fd_ = -1;
  }
}

bool SessionRunLock::IsHeld(const std::string& db_file, int64_t session_id) {
  if (db_file.empty()) {
    return false;
  }
  const std::string file = LockFileName(db_file);
  const int fd = ::open(file.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT) {
      return false;
    }
    Fail(file, "open", errno);
  }
  struct flock lock = ByteOf(session_id, F_WRLCK);
  const int rc = ::fcntl(fd, F_OFD_GETLK, &lock);
  const int error = errno;
  ::close(fd);
  if (rc != 0) {
    Fail(file, "query lock of session " + std::to_string(session_id), error);
  }
  return lock.l_type != F_UNLCK;
}

}  // namespace exo
