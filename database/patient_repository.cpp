#include "database/patient_repository.h"

#include <cstdio>
#include <string>

#include "database/audit_log.h"
#include "database/validation.h"

namespace exo {

namespace {

constexpr std::string_view kColumns =
    "id, code, name, birth_year, sex, height_m, weight_kg, thigh_length_m, shank_length_m, "
    "diagnosis, affected_side, notes, created_at, updated_at";

Patient ReadPatient(const Statement& row) {
  Patient p;
  p.id = row.Int64(0);
  p.code = row.Text(1);
  p.name = row.Text(2);
  p.birth_year = static_cast<int>(row.Int64(3));
  p.sex = ParseSex(row.Text(4));
  p.height_m = row.Double(5);
  p.weight_kg = row.Double(6);
  p.thigh_length_m = row.OptionalDouble(7);
  p.shank_length_m = row.OptionalDouble(8);
  p.diagnosis = row.Text(9);
  p.affected_side = ParseAffectedSide(row.Text(10));
  p.notes = row.Text(11);
  p.created_at = row.Text(12);
  p.updated_at = row.Text(13);
  return p;
}

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", value);
  return text;
}

std::string Number(const std::optional<double>& value) {
  return value ? Number(*value) : std::string("unset");
}

// "height_m 1.7 -> 1.72; notes changed"
std::string Diff(const Patient& a, const Patient& b) {
  std::string diff;
  auto add = [&diff](const std::string& item) {
    if (!diff.empty()) {
      diff += "; ";
    }
    diff += item;
  };
  auto text = [&add](const char* field, const std::string& x, const std::string& y) {
    if (x != y) {
      add(std::string(field) + " '" + x + "' -> '" + y + "'");
    }
  };
  auto number = [&add](const char* field, const auto& x, const auto& y) {
    if (x != y) {
      add(std::string(field) + " " + Number(x) + " -> " + Number(y));
    }
  };
  text("code", a.code, b.code);
  text("name", a.name, b.name);
  if (a.birth_year != b.birth_year) {
    add("birth_year " + std::to_string(a.birth_year) + " -> " + std::to_string(b.birth_year));
  }
  text("sex", std::string(SexName(a.sex)), std::string(SexName(b.sex)));
  number("height_m", a.height_m, b.height_m);
  number("weight_kg", a.weight_kg, b.weight_kg);
  number("thigh_length_m", a.thigh_length_m, b.thigh_length_m);
  number("shank_length_m", a.shank_length_m, b.shank_length_m);
  text("diagnosis", a.diagnosis, b.diagnosis);
  text("affected_side", std::string(AffectedSideName(a.affected_side)),
       std::string(AffectedSideName(b.affected_side)));
  if (a.notes != b.notes) {
    add("notes changed");
  }
  return diff;
}

}  // namespace

void PatientRepository::CheckCodeFree(const Patient& patient) const {
  Statement query = db_.Prepare("SELECT id FROM patients WHERE code = ? AND id <> ?");
  query.BindAll(patient.code, patient.id);
  if (query.Step()) {
    throw ValidationError("code", "patient code '" + patient.code +
                                      "' is already used by another patient (id " +
                                      std::to_string(query.Int64(0)) + ")");
  }
}

int64_t PatientRepository::Add(const Patient& patient, std::string_view who) {
  ValidateActor(who);
  ValidatePatient(patient);
  Transaction tx(db_);
  Patient p = patient;
  p.id = 0;
  CheckCodeFree(p);
  const std::string now = UtcTimestamp();
  db_.Prepare(
         "INSERT INTO patients (code, name, birth_year, sex, height_m, weight_kg, thigh_length_m, "
         "shank_length_m, diagnosis, affected_side, notes, created_at, updated_at) "
         "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")
      .BindAll(p.code, p.name, p.birth_year, SexName(p.sex), p.height_m, p.weight_kg,
               p.thigh_length_m, p.shank_length_m, p.diagnosis, AffectedSideName(p.affected_side),
               p.notes, now, now)
      .Run();
  const int64_t id = db_.LastInsertRowId();
  AuditLog(db_).Append(who, "patients", id, "insert", "registered patient " + p.code);
  tx.Commit();
  return id;
}

bool PatientRepository::Update(const Patient& patient, std::string_view who) {
  ValidateActor(who);
  ValidatePatient(patient);
  Transaction tx(db_);
  const Patient old = Get(patient.id);
  const std::string diff = Diff(old, patient);
  if (diff.empty()) {
    return false;
  }
  CheckCodeFree(patient);
  const Patient& p = patient;
  db_.Prepare(
         "UPDATE patients SET code = ?, name = ?, birth_year = ?, sex = ?, height_m = ?, "
         "weight_kg = ?, thigh_length_m = ?, shank_length_m = ?, diagnosis = ?, "
         "affected_side = ?, notes = ?, updated_at = ? WHERE id = ?")
      .BindAll(p.code, p.name, p.birth_year, SexName(p.sex), p.height_m, p.weight_kg,
               p.thigh_length_m, p.shank_length_m, p.diagnosis, AffectedSideName(p.affected_side),
               p.notes, UtcTimestamp(), p.id)
      .Run();
  AuditLog(db_).Append(who, "patients", p.id, "update", "patient " + old.code + ": " + diff);
  tx.Commit();
  return true;
}

void PatientRepository::Remove(int64_t id, std::string_view who) {
  ValidateActor(who);
  Transaction tx(db_);
  const Patient old = Get(id);
  Statement sessions = db_.Prepare("SELECT count(*) FROM sessions WHERE patient_id = ?");
  sessions.BindAll(id);
  sessions.Step();
  if (const int64_t n = sessions.Int64(0); n > 0) {
    throw DatabaseError("patient " + old.code + " has " + std::to_string(n) +
                        " session(s); a patient with sessions cannot be deleted");
  }
  db_.Prepare("DELETE FROM patients WHERE id = ?").BindAll(id).Run();
  AuditLog(db_).Append(who, "patients", id, "delete", "deleted patient " + old.code);
  tx.Commit();
}

std::optional<Patient> PatientRepository::Find(int64_t id) const {
  Statement query = db_.Prepare("SELECT " + std::string(kColumns) + " FROM patients WHERE id = ?");
  query.BindAll(id);
  if (!query.Step()) {
    return std::nullopt;
  }
  return ReadPatient(query);
}

std::optional<Patient> PatientRepository::FindByCode(std::string_view code) const {
  Statement query =
      db_.Prepare("SELECT " + std::string(kColumns) + " FROM patients WHERE code = ?");
  query.BindAll(code);
  if (!query.Step()) {
    return std::nullopt;
  }
  return ReadPatient(query);
}

Patient PatientRepository::Get(int64_t id) const {
  std::optional<Patient> patient = Find(id);
  if (!patient) {
    throw DatabaseError("database " + db_.path() + ": no patient with id " + std::to_string(id));
  }
  return *patient;
}

std::vector<Patient> PatientRepository::List() const {
  Statement query = db_.Prepare("SELECT " + std::string(kColumns) + " FROM patients ORDER BY code");
  std::vector<Patient> patients;
  while (query.Step()) {
    patients.push_back(ReadPatient(query));
  }
  return patients;
}

}  // namespace exo
