// exobalance-cli patient add --code C --name N --birth-year Y --sex female|male|other
//     --height-m H --weight-kg W [--thigh-m L] [--shank-m L] [--diagnosis TEXT]
//     [--affected-side left|right|both|none] [--notes TEXT] [--by WHO] [--db FILE] [--json]
// exobalance-cli patient edit --code C [any field of add but the code] [--by WHO] [--json]
// exobalance-cli patient list [--db FILE] [--json]
// exobalance-cli patient show --code C [--db FILE] [--json]
// (the options are command_table.cpp's)

#include <iomanip>
#include <iostream>

#include "app/cli/clinic_commands.h"
#include "app/cli/clinic_support.h"
#include "app/cli/command_table.h"
#include "database/patient_repository.h"
#include "database/validation.h"

namespace exo::cli {
namespace {

Sex ParseSexOption(const std::string& s) {
  if (s == "female") return Sex::kFemale;
  if (s == "male") return Sex::kMale;
  if (s == "other") return Sex::kOther;
  throw UsageError("--sex must be female, male or other, got '" + s + "'");
}

AffectedSide ParseSideOption(const std::string& s) {
  if (s == "left") return AffectedSide::kLeft;
  if (s == "right") return AffectedSide::kRight;
  if (s == "both") return AffectedSide::kBoth;
  if (s == "none") return AffectedSide::kNone;
  throw UsageError("--affected-side must be left, right, both or none, got '" + s + "'");
}

std::string Required(const Args& args, const std::string& name) {
  auto v = args.Optional(name);
  if (!v) throw UsageError("--" + name + " is required");
  return *v;
}

// the fields given on the command line, over `p` (add: over a blank patient)
void ApplyFields(const Args& args, Patient& p) {
  if (auto name = args.Optional("name")) p.name = *name;
  if (args.Has("birth-year")) {
    p.birth_year = static_cast<int>(
        args.Integer("birth-year", 0, limits::kMinBirthYear, CurrentUtcYear()));
  }
  if (auto sex = args.Optional("sex")) p.sex = ParseSexOption(*sex);
  if (args.Has("height-m")) {
    p.height_m = args.Number("height-m", 0, limits::kMinHeightM, limits::kMaxHeightM);
  }
  if (args.Has("weight-kg")) {
    p.weight_kg = args.Number("weight-kg", 0, limits::kMinWeightKg, limits::kMaxWeightKg);
  }
  if (args.Has("thigh-m")) {
    p.thigh_length_m = args.Number("thigh-m", 0, limits::kMinSegmentLengthM,
                                   limits::kMaxSegmentLengthM);
  }
  if (args.Has("shank-m")) {
    p.shank_length_m = args.Number("shank-m", 0, limits::kMinSegmentLengthM,
                                   limits::kMaxSegmentLengthM);
  }
  if (auto d = args.Optional("diagnosis")) p.diagnosis = *d;
  if (auto side = args.Optional("affected-side")) p.affected_side = ParseSideOption(*side);
  if (auto notes = args.Optional("notes")) p.notes = *notes;
}

int Add(const std::vector<std::string>& argv) {
  const Args args(argv, *FindCommandSpec("patient", "add"));
  Patient p;
  p.code = Required(args, "code");
  ApplyFields(args, p);
  const std::string who = Actor(args);
  // validate everything before the database file is opened (or created)
  try {
    ValidatePatient(p);
  } catch (const ValidationError& e) {
    throw UsageError(e.what());
  }
  auto db = OpenDatabase(args, /*may_create=*/true);
  PatientRepository repo(*db);
  int64_t id = 0;
  try {
    id = repo.Add(p, who);
  } catch (const ValidationError& e) {
    throw UsageError(e.what());
  }
  const Patient stored = repo.Get(id);
  if (args.Flag("json")) {
    std::cout << PatientJson(stored).dump() << "\n";
  } else {
    std::cout << "patient " << stored.code << " registered (id " << id << ") in " << db->path()
              << "\n";
  }
  return 0;
}

int Edit(const std::vector<std::string>& argv) {
  const Args args(argv, *FindCommandSpec("patient", "edit"));
  const std::string who = Actor(args);
  auto db = OpenDatabase(args, /*may_create=*/false);
  PatientRepository repo(*db);
  Patient p = RequirePatient(*db, Required(args, "code"));
  ApplyFields(args, p);  // every value checked before anything is written
  bool changed = false;
  try {
    changed = repo.Update(p, who);
  } catch (const ValidationError& e) {
    throw UsageError(e.what());
  }
  const Patient stored = repo.Get(p.id);
  if (args.Flag("json")) {
    nlohmann::json j = PatientJson(stored);
    j["changed"] = changed;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "patient " << stored.code << (changed ? " updated" : ": nothing changed")
              << " in " << db->path() << "\n";
  }
  return 0;
}

int Show(const std::vector<std::string>& argv) {
  const Args args(argv, *FindCommandSpec("patient", "show"));
  auto db = OpenDatabase(args, /*may_create=*/false);
  const Patient p = RequirePatient(*db, Required(args, "code"));
  if (args.Flag("json")) {
    std::cout << PatientJson(p).dump() << "\n";
    return 0;
  }
  auto length = [](const std::optional<double>& v) {
    return v ? std::to_string(*v) + " m" : std::string("not measured");
  };
  std::cout << "patient " << p.code << " (id " << p.id << "): " << p.name << ", born "
            << p.birth_year << ", " << SexName(p.sex) << "\n  height " << p.height_m
            << " m, weight " << p.weight_kg << " kg, thigh " << length(p.thigh_length_m)
            << ", shank " << length(p.shank_length_m) << "\n  diagnosis: "
            << (p.diagnosis.empty() ? "-" : p.diagnosis) << ", affected side "
            << AffectedSideName(p.affected_side) << "\n";
  if (!p.notes.empty()) std::cout << "  notes: " << p.notes << "\n";
  std::cout << "  registered " << p.created_at << ", last changed " << p.updated_at << "\n";
  return 0;
}

int List(const std::vector<std::string>& argv) {
  const Args args(argv, *FindCommandSpec("patient", "list"));
  auto db = OpenDatabase(args, /*may_create=*/false);
  const std::vector<Patient> patients = PatientRepository(*db).List();
  if (args.Flag("json")) {
    nlohmann::json j = nlohmann::json::array();
    for (const Patient& p : patients) j.push_back(PatientJson(p));
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::cout << std::left << std::setw(6) << "id" << std::setw(12) << "code" << std::setw(24)
            << "name" << std::setw(6) << "born" << std::setw(8) << "sex" << std::setw(8)
            << "height" << std::setw(8) << "weight" << "affected\n";
  for (const Patient& p : patients) {
    std::cout << std::left << std::setw(6) << p.id << std::setw(12) << p.code << std::setw(24)
              << p.name << std::setw(6) << p.birth_year << std::setw(8) << SexName(p.sex)
              << std::setw(8) << p.height_m << std::setw(8) << p.weight_kg
              << AffectedSideName(p.affected_side) << "\n";
  }
  return 0;
}

}  // namespace

int PatientCommand(const std::vector<std::string>& args) {
  const std::string sub = args.empty() ? "" : args[0];
  const std::vector<std::string> rest(args.begin() + (args.empty() ? 0 : 1), args.end());
  if (sub == "add") return Add(rest);
  if (sub == "edit") return Edit(rest);
  if (sub == "list") return List(rest);
  if (sub == "show") return Show(rest);
  throw UsageError("patient needs a subcommand: add, edit, list or show, got '" + sub + "'");
}

}  // namespace exo::cli
