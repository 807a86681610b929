#pragma once
// RAII prepared statement over the sqlite3 C API (DESIGN.md "Ownership").

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

#include "database/database_error.h"

struct sqlite3;
struct sqlite3_stmt;

namespace exo {

/// One prepared SQL statement; owns its sqlite3_stmt and finalizes it on destruction.
/// Parameters are 1-based (SQLite's convention), columns 0-based. Not thread-safe: use it on the
/// thread that uses its connection. Every failing call throws DatabaseError naming the database
/// file, the statement and SQLite's message. Must not outlive the connection that prepared it.
class Statement {
 public:
  /// Prepares `sql` (exactly one statement) on `db`; `file` names the database in errors.
  /// Throws DatabaseError on a syntax error or an unknown table/column.
  Statement(sqlite3* db, std::string_view sql, std::string file);
  ~Statement();
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  /// Binds parameter `index` (1-based): integers and bool as INTEGER, floating point as REAL
  /// (NaN becomes NULL, as SQLite stores it), strings as TEXT (copied), std::nullopt or an empty
  /// std::optional as NULL. Throws DatabaseError.
  template <typename T>
  Statement& Bind(int index, const T& value) {
    using V = std::decay_t<T>;
    if constexpr (std::is_same_v<V, std::nullopt_t> || std::is_same_v<V, std::nullptr_t>) {
      BindNull(index);
    } else if constexpr (IsOptional<V>::value) {
      if (value.has_value()) {
        Bind(index, *value);
      } else {
        BindNull(index);
      }
    } else if constexpr (std::is_enum_v<V>) {
      BindInt64(index, static_cast<int64_t>(value));
    } else if constexpr (std::is_integral_v<V>) {
      BindInt64(index, static_cast<int64_t>(value));
    } else if constexpr (std::is_floating_point_v<V>) {
      BindDouble(index, static_cast<double>(value));
    } else {
      BindText(index, std::string_view(value));
    }
    return *this;
  }

  /// Binds every argument in order to parameters 1, 2, ... Throws DatabaseError.
  template <typename... Args>
  Statement& BindAll(const Args&... args) {
    int index = 1;
    (Bind(index++, args), ...);
    return *this;
  }

  /// Advances to the next row: true when a row is available, false when the statement is done.
  /// Throws DatabaseError (constraint violations, busy after the timeout, I/O errors, ...).
  bool Step();
  /// Runs a statement that returns no rows to completion. Throws DatabaseError.
  void Run();
  /// Resets the statement for another execution and clears its bindings.
  void Reset() noexcept;

  /// INTEGER column of the current row (0-based); NULL reads as 0.
  int64_t Int64(int column) const;
  /// REAL column; NULL reads as NaN (SQLite stores a bound NaN as NULL, so NaN round-trips).
  double Double(int column) const;
  /// TEXT column; NULL reads as "".
  std::string Text(int column) const;
  /// True when the column is NULL.
  bool IsNull(int column) const;
  /// The column's value, or std::nullopt when it is NULL.
  std::optional<int64_t> OptionalInt64(int column) const;
  /// The column's value, or std::nullopt when it is NULL.
  std::optional<double> OptionalDouble(int column) const;
  /// The column's value, or std::nullopt when it is NULL.
  std::optional<std::string> OptionalText(int column) const;

  /// The statement's SQL text, as prepared.
  const std::string& sql() const noexcept { return sql_; }

 private:
  template <typename T>
  struct IsOptional : std::false_type {};
  template <typename T>
  struct IsOptional<std::optional<T>> : std::true_type {};

  void BindNull(int index);
  void BindInt64(int index, int64_t value);
  void BindDouble(int index, double value);
  void BindText(int index, std::string_view value);
  [[noreturn]] void Fail(const char* what, int rc) const;

  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
  std::string sql_;
  std::string file_;
};

/// Error text in the project's format: "database <file>: <operation>: <cause>".
std::string DatabaseErrorText(std::string_view file, std::string_view operation,
                              std::string_view cause);

}  // namespace exo
