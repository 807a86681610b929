#pragma once
// Errors of the database layer (DESIGN.md "Errors"): every message names the file, the
// operation and the cause, so the UI can show it as is.

#include <stdexcept>
#include <string>

namespace exo {

/// A failed database operation: the message names the database file, the SQL operation and
/// SQLite's own message. `sqlite_code()` is SQLite's extended result code (0 when the error did
/// not come from SQLite, e.g. a refused schema version or an invalid state transition).
class DatabaseError : public std::runtime_error {
 public:
  /// `message` is the complete, user-readable text.
  explicit DatabaseError(const std::string& message, int sqlite_code = 0)
      : std::runtime_error(message), sqlite_code_(sqlite_code) {}

  /// SQLite extended result code (SQLITE_CONSTRAINT_UNIQUE, SQLITE_BUSY, ...) or 0.
  int sqlite_code() const noexcept { return sqlite_code_; }

 private:
  int sqlite_code_;
};

/// Refused user input: the message names the record, field, value and the expected range
/// ("patient height_m = 3.1 is outside [0.5, 2.5] m"). Nothing was written. `field()` is the
/// column / struct member name, so the GUI can mark the offending widget.
class ValidationError : public DatabaseError {
 public:
  ValidationError(std::string field, const std::string& message)
      : DatabaseError(message), field_(std::move(field)) {}

  /// Name of the offending field ("height_m", "code", ...).
  const std::string& field() const noexcept { return field_; }

 private:
  std::string field_;
};

}  // namespace exo
