#include "database/database.h"

#include <sqlite3.h>

#include <string>

#include "database/database_location.h"
#include "database/migrations.h"
#include "database/session_recovery.h"

namespace exo {

namespace {

// first column of the first row; the statement is finalized before returning
int64_t QueryInt64(const Database& db, std::string_view sql) {
  Statement query = db.Prepare(sql);
  return query.Step() ? query.Int64(0) : 0;
}

}  // namespace

Database::Database(const std::string& path, const DatabaseOptions& options) : path_(path) {
  if (!path.empty() && path != ":memory:") CreateOwnerOnlyIfMissing(path);  // 0600, not umask's
  const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX;
  const int rc = sqlite3_open_v2(path.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string cause = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close_v2(db_);
    db_ = nullptr;
    throw DatabaseError(DatabaseErrorText(path, "open", cause), rc);
  }
  try {
    sqlite3_extended_result_codes(db_, 1);
    sqlite3_busy_timeout(db_, static_cast<int>(options.busy_timeout.count()));
    const char* name = sqlite3_db_filename(db_, "main");
    file_name_ = name != nullptr ? name : "";
    CheckFileIsOurs();
    Configure();
    Migrate();
    interrupted_ = MarkOrphanedSessionsInterrupted(*this, options.recovery_actor);
  } catch (...) {
    sqlite3_close_v2(db_);
    db_ = nullptr;
    throw;
  }
}

Database::~Database() {
  // statements are finalized by their owners first; close_v2 defers if one is still alive
  sqlite3_close_v2(db_);
}

Statement Database::Prepare(std::string_view sql) const { return Statement(db_, sql, path_); }

void Database::Exec(std::string_view sql) const {
  char* message = nullptr;
  const std::string text(sql);
  const int rc = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &message);
  if (rc != SQLITE_OK) {
    const std::string cause = message != nullptr ? message : sqlite3_errstr(rc);
    sqlite3_free(message);
    std::string operation = text.substr(0, text.find('\n'));
    if (operation.size() > 90) {
      operation = operation.substr(0, 90) + " ...";
    }
    throw DatabaseError(DatabaseErrorText(path_, operation, cause), sqlite3_extended_errcode(db_));
  }
}

int64_t Database::LastInsertRowId() const noexcept { return sqlite3_last_insert_rowid(db_); }

int64_t Database::Changes() const noexcept { return sqlite3_changes64(db_); }

bool Database::InAutocommit() const noexcept { return sqlite3_get_autocommit(db_) != 0; }

void Database::CheckFileIsOurs() {
  // read-only checks first: a refused file is left exactly as it was
  int32_t application_id = 0;
  try {
    application_id = static_cast<int32_t>(QueryInt64(*this, "PRAGMA application_id"));
  } catch (const DatabaseError& e) {
    if ((e.sqlite_code() & 0xff) == SQLITE_NOTADB) {
      throw DatabaseError("file " + path_ +
                              " is not an ExoBalance database: it is not an SQLite file (" +
                              e.what() + ")",
                          e.sqlite_code());
    }
    throw;
  }
  const int64_t version = QueryInt64(*this, "PRAGMA user_version");
  const int64_t object_count = QueryInt64(*this, "SELECT count(*) FROM sqlite_schema");

  if (application_id != kApplicationId &&
      (application_id != 0 || version != 0 || object_count != 0)) {
    throw DatabaseError("file " + path_ + " is not an ExoBalance database: it is an SQLite " +
                        "database of another application (application_id " +
                        std::to_string(application_id) + ", user_version " +
                        std::to_string(version) + ", " + std::to_string(object_count) +
                        " schema objects); it was not changed");
  }
  if (version > LatestSchemaVersion()) {
    throw DatabaseError("file " + path_ + " was written by a newer ExoBalance (schema " +
                        std::to_string(version) + ", this build supports " +
                        std::to_string(LatestSchemaVersion()) + ")");
  }
}

void Database::Configure() {
  if (!file_name_.empty()) {
    std::string mode;
    {
      Statement journal = Prepare("PRAGMA journal_mode = WAL");
      mode = journal.Step() ? journal.Text(0) : "";
    }
    if (mode != "wal") {
      throw DatabaseError(DatabaseErrorText(path_, "PRAGMA journal_mode = WAL",
                                            "journal mode is '" + mode + "', WAL is required"));
    }
  }
  // NORMAL in WAL mode: a commit survives a killed process; only a power loss may undo the last
  Exec("PRAGMA synchronous = NORMAL; PRAGMA foreign_keys = ON");
  if (QueryInt64(*this, "PRAGMA foreign_keys") != 1) {
    throw DatabaseError(DatabaseErrorText(path_, "PRAGMA foreign_keys = ON",
                                          "this SQLite cannot enforce foreign keys"));
  }
}

void Database::Migrate() {
  // A migration may rebuild a table (kV3): foreign keys must be off meanwhile, or dropping the old
  // table would cascade into its children. PRAGMA foreign_keys is a no-op inside a transaction,
  // so it is switched here and restored on every path; each migration checks the keys itself
  // before it commits.
  struct ForeignKeysBackOn {
    sqlite3* db;
    bool off = false;
    ~ForeignKeysBackOn() {
      if (off) sqlite3_exec(db, "PRAGMA foreign_keys = ON", nullptr, nullptr, nullptr);
    }
  } keys{db_};
  if (QueryInt64(*this, "PRAGMA user_version") < LatestSchemaVersion()) {
    Exec("PRAGMA foreign_keys = OFF");
    keys.off = true;
  }
  for (const Migration& migration : Migrations()) {
    Transaction tx(*this);
    // re-read under the write lock: another connection may have migrated meanwhile
    const int64_t current = QueryInt64(*this, "PRAGMA user_version");
    if (current >= migration.version) {
      continue;  // the transaction rolls back, nothing was done
    }
    if (current != migration.version - 1) {
      throw DatabaseError(DatabaseErrorText(path_, "migrate",
                                            "schema " + std::to_string(current) +
                                                " cannot be upgraded by migration " +
                                                std::to_string(migration.version)));
    }
    try {
      Exec(migration.sql);
      if (migration.version == 1) {
        Exec("PRAGMA application_id = " + std::to_string(kApplicationId));
      }
      Exec("PRAGMA user_version = " + std::to_string(migration.version));
      if (QueryInt64(*this, "SELECT count(*) FROM pragma_foreign_key_check") != 0) {
        throw DatabaseError(DatabaseErrorText(path_, "PRAGMA foreign_key_check",
                                              "the migrated rows break a foreign key"));
      }
      tx.Commit();
    } catch (const DatabaseError& e) {
      throw DatabaseError("file " + path_ + ": migration " + std::to_string(migration.version) +
                              " (" + std::string(migration.description) + ") failed: " + e.what(),
                          e.sqlite_code());
    }
  }
  schema_version_ = static_cast<int>(QueryInt64(*this, "PRAGMA user_version"));
}

Transaction::Transaction(const Database& db) : db_(db), nested_(!db.InAutocommit()) {
  db_.Exec(nested_ ? "SAVEPOINT exo_nested" : "BEGIN IMMEDIATE");
}

Transaction::~Transaction() {
  if (done_) {
    return;
  }
  // a failing rollback leaves SQLite's own automatic rollback, nothing more can be done here
  sqlite3_exec(db_.handle(), nested_ ? "ROLLBACK TO exo_nested; RELEASE exo_nested" : "ROLLBACK",
               nullptr, nullptr, nullptr);
}

void Transaction::Commit() {
  db_.Exec(nested_ ? "RELEASE exo_nested" : "COMMIT");
  done_ = true;
}

}  // namespace exo
