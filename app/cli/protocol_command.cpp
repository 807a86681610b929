// exobalance-cli protocol import --db FILE --file JSON [--by WHO] [--json]
// exobalance-cli protocol list --db FILE [--json]

#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "app/cli/clinic_commands.h"
#include "app/cli/clinic_support.h"
#include "database/protocol_repository.h"
#include "database/validation.h"

namespace exo::cli {
namespace {

int Import(const std::vector<std::string>& argv) {
  const Args args(argv, {"db", "file", "by"}, {"json"});
  const auto file = args.Optional("file");
  if (!file) throw UsageError("--file JSON is required");
  const std::string who = Actor(args);
  // parse and validate before the database is opened
  std::ifstream in(*file, std::ios::binary);
  if (!in) throw UsageError("cannot read protocol file '" + *file + "'");
  std::ostringstream text;
  text << in.rdbuf();
  ProtocolRecord record;
  try {
    const Protocol protocol = Protocol::FromJson(text.str(), *file);
    record = ToProtocolRecord(protocol, text.str());
    ValidateProtocol(record);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  } catch (const ValidationError& e) {
    throw UsageError(std::string("protocol file ") + *file + ": " + e.what());
  }
  auto db = OpenDatabase(args, /*may_create=*/true);
  ProtocolRepository repo(*db);
  int64_t id = 0;
  try {
    id = repo.Add(record, who);
  } catch (const ValidationError& e) {
    throw UsageError(e.what());
  }
  const ProtocolRecord stored = repo.Get(id);
  if (args.Flag("json")) {
    std::cout << ProtocolJson(stored).dump() << "\n";
  } else {
    std::cout << "protocol '" << stored.name << "' imported (id " << id << ", "
              << stored.events.size() << " events) into " << db->path() << "\n";
  }
  return 0;
}

int List(const std::vector<std::string>& argv) {
  const Args args(argv, {"db"}, {"json"});
  auto db = OpenDatabase(args, /*may_create=*/false);
  const std::vector<ProtocolRecord> protocols = ProtocolRepository(*db).List();
  if (args.Flag("json")) {
    nlohmann::json j = nlohmann::json::array();
    for (const ProtocolRecord& p : protocols) j.push_back(ProtocolJson(p));
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::cout << std::left << std::setw(6) << "id" << std::setw(24) << "name" << std::setw(8)
            << "events" << "description\n";
  for (const ProtocolRecord& p : protocols) {
    std::cout << std::left << std::setw(6) << p.id << std::setw(24) << p.name << std::setw(8)
              << p.events.size() << p.description.substr(0, 80) << "\n";
  }
  return 0;
}

}  // namespace

int ProtocolCommand(const std::vector<std::string>& args) {
  const std::string sub = args.empty() ? "" : args[0];
  const std::vector<std::string> rest(args.begin() + (args.empty() ? 0 : 1), args.end());
  if (sub == "import") return Import(rest);
  if (sub == "list") return List(rest);
  throw UsageError("protocol needs a subcommand: import or list, got '" + sub + "'");
}

}  // namespace exo::cli
