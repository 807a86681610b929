#pragma once
// One connection to an ExoBalance database file (DESIGN.md "A session, as data").

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "database/database_error.h"
#include "database/statement.h"

struct sqlite3;

namespace exo {

/// How a connection is opened.
struct DatabaseOptions {
  /// How long a statement waits for another connection's write lock before failing (SQLITE_BUSY).
  std::chrono::milliseconds busy_timeout{5000};
  /// Recorded in the audit log as "who" when the open marks orphaned sessions interrupted.
  std::string recovery_actor = "exobalance";
};

/// An open SQLite connection with ExoBalance's settings: WAL journal, synchronous=NORMAL (a
/// committed transaction survives a killed process; only a power loss may lose the last ones),
/// foreign keys on, a busy timeout. Opening creates the file if needed, refuses a file that is
/// not SQLite, belongs to another application, or was written by a newer ExoBalance (all before
/// anything is changed), applies the pending numbered migrations (migrations.h), then marks every
/// session left 'running' by a dead recorder 'interrupted' (with an audit row).
///
/// Threads: a connection may be used by one thread at a time (it may be handed over to another
/// thread, as SqliteRecorder does). Use one connection per thread; SQLite serialises writers
/// between connections and processes. Not movable: repositories hold references to it.
class Database {
 public:
  /// Opens or creates `path` (":memory:" for a private in-memory database). Throws
  /// DatabaseError naming the file: not an SQLite file, another application's database, a
  /// newer schema ("file X was written by a newer ExoBalance (schema N, this build supports
  /// M)"), or any SQLite failure.
  explicit Database(const std::string& path, const DatabaseOptions& options = {});
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  /// Path as given to the constructor.
  const std::string& path() const noexcept { return path_; }
  /// Absolute file name SQLite resolved ("" for an in-memory database).
  const std::string& file_name() const noexcept { return file_name_; }
  /// Raw handle, for the few things the wrappers do not cover. Owned by this object.
  sqlite3* handle() const noexcept { return db_; }

  /// Prepares one statement. Throws DatabaseError.
  Statement Prepare(std::string_view sql) const;
  /// Executes one or more statements without results (DDL, PRAGMA). Throws DatabaseError.
  void Exec(std::string_view sql) const;
  /// Row id of the last successful INSERT on this connection.
  int64_t LastInsertRowId() const noexcept;
  /// Rows changed by the last INSERT/UPDATE/DELETE on this connection.
  int64_t Changes() const noexcept;
  /// True while no transaction is open on this connection.
  bool InAutocommit() const noexcept;

  /// Schema version of the file (PRAGMA user_version) after migration.
  int schema_version() const noexcept { return schema_version_; }
  /// Ids of the sessions this open found 'running' without a live recorder and marked
  /// 'interrupted' (empty in the usual case).
  const std::vector<int64_t>& interrupted_at_open() const noexcept { return interrupted_; }

  /// SQLite's application_id of ExoBalance files ("EXOB").
  static constexpr int32_t kApplicationId = 0x45584F42;

 private:
  void CheckFileIsOurs();
  void Configure();
  void Migrate();

  std::string path_;
  std::string file_name_;
  sqlite3* db_ = nullptr;
  int schema_version_ = 0;
  std::vector<int64_t> interrupted_;
};

/// RAII write transaction. At top level it is BEGIN IMMEDIATE (takes the write lock at once, so
/// it waits on the busy timeout instead of failing later on a lock upgrade); inside another
/// transaction it is a SAVEPOINT. Rolled back on destruction unless Commit() was called.
/// Same thread rules as the connection.
class Transaction {
 public:
  /// Begins. Throws DatabaseError (e.g. SQLITE_BUSY after the busy timeout).
  explicit Transaction(const Database& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;

  /// Commits (or releases the savepoint). Throws DatabaseError; the transaction is then rolled
  /// back by the destructor.
  void Commit();

 private:
  const Database& db_;
  bool nested_ = false;
  bool done_ = false;
};

}  // namespace exo
