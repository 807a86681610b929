#pragma once
// Patients: registration, edits and removal, each validated and audited.

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "database/database.h"
#include "database/records.h"

namespace exo {

/// Reads and writes patients. Every change is validated first (ValidationError, nothing
/// written) and writes an audit row in the same transaction. Same thread rules as the Database.
class PatientRepository {
 public:
  /// Works on `db`, which must outlive this object.
  explicit PatientRepository(const Database& db) : db_(db) {}

  /// Registers `patient` (its id and timestamps are ignored) and returns the new id. Throws
  /// ValidationError for invalid fields or a code already in use (case-insensitive), and
  /// DatabaseError.
  int64_t Add(const Patient& patient, std::string_view who);
  /// Stores the edited `patient` (found by patient.id). Returns false, writing nothing, when no
  /// field changed. The audit row lists the changed fields. Throws ValidationError, and
  /// DatabaseError when the patient does not exist.
  bool Update(const Patient& patient, std::string_view who);
  /// Deletes a patient without sessions. Throws DatabaseError when the patient does not exist
  /// or has sessions (clinical records are never deleted with their patient).
  void Remove(int64_t id, std::string_view who);

  /// The patient with `id`, if any.
  std::optional<Patient> Find(int64_t id) const;
  /// The patient with `code` (case-insensitive), if any.
  std::optional<Patient> FindByCode(std::string_view code) const;
  /// The patient with `id`; throws DatabaseError when there is none.
  Patient Get(int64_t id) const;
  /// All patients, ordered by code.
  std::vector<Patient> List() const;

 private:
  void CheckCodeFree(const Patient& patient) const;

  const Database& db_;
};

}  // namespace exo
