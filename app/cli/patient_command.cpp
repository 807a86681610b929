// exobalance-cli patient add --db FILE --code C --name N --birth-year Y --sex female|male|other
//     --height-m H --weight-kg W [--thigh-m L] [--shank-m L] [--diagnosis TEXT]
//     [--affected-side left|right|both|none] [--notes TEXT] [--by WHO] [--json]
// exobalance-cli patient list --db FILE [--json]

#include <iomanip>
#include <iostream>

#include "app/cli/clinic_commands.h"
#include "app/cli/clinic_support.h"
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

int Add(const std::vector<std::string>& argv) {
  const Args args(argv,
                  {"db", "code", "name", "birth-year", "sex", "height-m", "weight-kg", "thigh-m",
                   "shank-m", "diagnosis", "affected-side", "notes", "by"},
                  {"json"});
  Patient p;
  p.code = Required(args, "code");
  p.name = Required(args, "name");
  if (!args.Has("birth-year")) throw UsageError("--birth-year is required");
  p.birth_year = static_cast<int>(
      args.Integer("birth-year", 0, limits::kMinBirthYear, CurrentUtcYear()));
  p.sex = ParseSexOption(Required(args, "sex"));
  if (!args.Has("height-m")) throw UsageError("--height-m is required");
  if (!args.Has("weight-kg")) throw UsageError("--weight-kg is required");
  p.height_m = args.Number("height-m", 0, limits::kMinHeightM, limits::kMaxHeightM);
  p.weight_kg = args.Number("weight-kg", 0, limits::kMinWeightKg, limits::kMaxWeightKg);
  if (args.Has("thigh-m")) {
    p.thigh_length_m = args.Number("thigh-m", 0, limits::kMinSegmentLengthM,
                                   limits::kMaxSegmentLengthM);
  }
  if (args.Has("shank-m")) {
    p.shank_length_m = args.Number("shank-m", 0, limits::kMinSegmentLengthM,
                                   limits::kMaxSegmentLengthM);
  }
  p.diagnosis = args.String("diagnosis", "");
  p.affected_side = ParseSideOption(args.String("affected-side", "none"));
  p.notes = args.String("notes", "");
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

int List(const std::vector<std::string>& argv) {
  const Args args(argv, {"db"}, {"json"});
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
  if (sub == "list") return List(rest);
  throw UsageError("patient needs a subcommand: add or list, got '" + sub + "'");
}

}  // namespace exo::cli
