// exobalance-cli protocol import --file JSON [--by WHO] [--db FILE] [--json]
// exobalance-cli protocol list [--db FILE] [--json]
// exobalance-cli protocol show --name NAME [--db FILE] [--json]
// (the options are command_table.cpp's)

#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "app/cli/clinic_commands.h"
#include "app/cli/clinic_support.h"
#include "app/cli/command_table.h"
#include "database/protocol_repository.h"
#include "database/validation.h"

namespace exo::cli {
namespace {

int Import(const std::vector<std::string>& argv) {
  const Args args(argv, *FindCommandSpec("protocol", "import"));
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

int Show(const std::vector<std::string>& argv) {
  const Args args(argv, *FindCommandSpec("protocol", "show"));
  const std::string name = args.String("name", "");
  auto db = OpenDatabase(args, /*may_create=*/false);
  const std::optional<ProtocolRecord> p = ProtocolRepository(*db).FindByName(name);
  if (!p) {
    throw UsageError("no protocol named '" + name + "' in " + db->path() + " (see 'protocol list')");
  }
  if (args.Flag("json")) {
    nlohmann::json j = ProtocolJson(*p);
    j["json"] = p->json;  // the stored file, verbatim
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::cout << "protocol '" << p->name << "' (id " << p->id << "), " << p->events.size()
            << " events, stored " << p->created_at << "\n";
  if (!p->description.empty()) std::cout << "  " << p->description << "\n";
  for (std::size_t i = 0; i < p->events.size(); ++i) {
    const ProtocolEventRow& e = p->events[i];
    std::cout << "  " << i << ": " << e.kind << " at " << e.trigger_kind << " " << e.trigger_value;
    if (e.trigger_value_max) std::cout << ".." << *e.trigger_value_max;
    if (e.trigger_kind == "phase") std::cout << " of cycle " << e.trigger_cycle;
    if (!e.trigger_joint.empty()) std::cout << " (" << e.trigger_joint << ")";
    std::cout << ", " << e.segment << ", " << e.magnitude_n;
    if (e.magnitude_max_n) std::cout << ".." << *e.magnitude_max_n;
    std::cout << " N for " << e.duration_s << " s, direction (" << e.direction[0] << ", "
              << e.direction[1] << ", " << e.direction[2] << ")\n";
  }
  return 0;
}

int List(const std::vector<std::string>& argv) {
  const Args args(argv, *FindCommandSpec("protocol", "list"));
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
  if (sub == "show") return Show(rest);
  throw UsageError("protocol needs a subcommand: import, list or show, got '" + sub + "'");
}

}  // namespace exo::cli
