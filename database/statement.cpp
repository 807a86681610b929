#include "database/statement.h"

#include <sqlite3.h>

#include <limits>
#include <utility>

namespace exo {

namespace {

// the first line of a statement, short enough for an error message
std::string OperationName(std::string_view sql) {
  std::size_t start = sql.find_first_not_of(" \t\r\n");
  if (start == std::string_view::npos) {
    return "(empty statement)";
  }
  sql.remove_prefix(start);
  std::size_t end = sql.find('\n');
  std::string op(sql.substr(0, end));
  constexpr std::size_t kMax = 90;
  if (op.size() > kMax || end != std::string_view::npos) {
    op = op.substr(0, kMax) + " ...";
  }
  return op;
}

}  // namespace

std::string DatabaseErrorText(std::string_view file, std::string_view operation,
                              std::string_view cause) {
  std::string text = "database ";
  text += file.empty() ? std::string_view("(in memory)") : file;
  text += ": ";
  text += operation;
  text += ": ";
  text += cause;
  return text;
}

Statement::Statement(sqlite3* db, std::string_view sql, std::string file)
    : db_(db), sql_(sql), file_(std::move(file)) {
  const int rc =
      sqlite3_prepare_v2(db_, sql_.c_str(), static_cast<int>(sql_.size()), &stmt_, nullptr);
  if (rc != SQLITE_OK) {
    Fail("prepare", rc);
  }
  if (stmt_ == nullptr) {
    throw DatabaseError(DatabaseErrorText(file_, OperationName(sql_), "no SQL statement"));
  }
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement::Statement(Statement&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)),
      stmt_(std::exchange(other.stmt_, nullptr)),
      sql_(std::move(other.sql_)),
      file_(std::move(other.file_)) {}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(stmt_);
    db_ = std::exchange(other.db_, nullptr);
    stmt_ = std::exchange(other.stmt_, nullptr);
    sql_ = std::move(other.sql_);
    file_ = std::move(other.file_);
  }
  return *this;
}

void Statement::Fail(const char* what, int rc) const {
  // sqlite3_errmsg describes the most recent failure on this connection, which is ours
  std::string cause = sqlite3_errmsg(db_);
  const int extended = sqlite3_extended_errcode(db_);
  std::string operation = OperationName(sql_);
  if (std::string_view(what) != "step") {
    operation = std::string(what) + " " + operation;
  }
  throw DatabaseError(DatabaseErrorText(file_, operation, cause), extended != 0 ? extended : rc);
}

void Statement::BindNull(int index) {
  const int rc = sqlite3_bind_null(stmt_, index);
  if (rc != SQLITE_OK) {
    Fail("bind", rc);
  }
}

void Statement::BindInt64(int index, int64_t value) {
  const int rc = sqlite3_bind_int64(stmt_, index, value);
  if (rc != SQLITE_OK) {
    Fail("bind", rc);
  }
}

void Statement::BindDouble(int index, double value) {
  const int rc = sqlite3_bind_double(stmt_, index, value);
  if (rc != SQLITE_OK) {
    Fail("bind", rc);
  }
}

void Statement::BindText(int index, std::string_view value) {
  const int rc =
      sqlite3_bind_text64(stmt_, index, value.data(), value.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
  if (rc != SQLITE_OK) {
    Fail("bind", rc);
  }
}

bool Statement::Step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) {
    return true;
  }
  if (rc == SQLITE_DONE) {
    return false;
  }
  Fail("step", rc);
}

void Statement::Run() {
  while (Step()) {
  }
}

void Statement::Reset() noexcept {
  // the error of a failed step was already reported by Step(); reset repeats it, ignore
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

int64_t Statement::Int64(int column) const { return sqlite3_column_int64(stmt_, column); }

double Statement::Double(int column) const {
  if (sqlite3_column_type(stmt_, column) == SQLITE_NULL) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return sqlite3_column_double(stmt_, column);
}

std::string Statement::Text(int column) const {
  const unsigned char* text = sqlite3_column_text(stmt_, column);
  if (text == nullptr) {
    return {};
  }
  return std::string(reinterpret_cast<const char*>(text),
                     static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)));
}

bool Statement::IsNull(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

std::optional<int64_t> Statement::OptionalInt64(int column) const {
  if (IsNull(column)) {
    return std::nullopt;
  }
  return Int64(column);
}

std::optional<double> Statement::OptionalDouble(int column) const {
  if (IsNull(column)) {
    return std::nullopt;
  }
  return sqlite3_column_double(stmt_, column);
}

std::optional<std::string> Statement::OptionalText(int column) const {
  if (IsNull(column)) {
    return std::nullopt;
  }
  return Text(column);
}

}  // namespace exo
