#include "app/gui/demo_data.h"

#include <algorithm>
#include <filesystem>

#include "core/sim/protocol.h"
#include "database/patient_repository.h"
#include "database/protocol_repository.h"
#include "database/session_repository.h"
#include "ui/records/protocol_rows.h"

namespace exo::gui {

SeedReport seedDemoData(const Database& db, const std::string& protocols_dir, const std::string& who) {
  SeedReport report;
  PatientRepository patients(db);
  ProtocolRepository protocols(db);
  if (!patients.List().empty() || !protocols.List().empty() || !SessionRepository(db).ListAll().empty()) {
    return report;
  }
  Patient demo;
  demo.code = "DEMO-001";
  demo.name = "Demo Patient";
  demo.birth_year = 1968;
  demo.sex = Sex::kOther;
  demo.height_m = 1.75;
  demo.weight_kg = 75;
  demo.thigh_length_m = 0.45;
  demo.shank_length_m = 0.43;
  demo.diagnosis = "demonstration record (not a real person)";
  demo.affected_side = AffectedSide::kNone;
  demo.notes = "Created at the first start so that the application can be tried at once.";
  patients.Add(demo, who);

  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(protocols_dir, ec)) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    try {
      protocols.Add(ui::protocolRecord(Protocol::Load(file.string())), who);
      ++report.protocols_added;
    } catch (const std::exception& e) {
      report.errors += file.string() + ": " + e.what() + "\n";
    }
  }
  if (ec) report.errors += protocols_dir + ": " + ec.message() + "\n";
  report.seeded = true;
  return report;
}

}  // namespace exo::gui
