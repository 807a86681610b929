#pragma once
// Shared pieces of the clinical-record commands (patient, protocol, session, report, export):
// opening the database, resolving user references, JSON forms of the records. Every problem
// with user input becomes a UsageError (exit code 2) that names it, before anything is written.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/cli/cli_args.h"
#include "core/sim/protocol.h"
#include "database/database.h"
#include "database/records.h"

namespace exo::cli {

/// The database named by --db (RunProgram puts DefaultDatabasePath() there when it is not given).
/// `may_create`: a missing file is created owner-only (patient add, protocol import), and so are
/// the missing directories of the default path; otherwise a missing file is a UsageError. A file
/// that is not an ExoBalance database (or a newer one) is a UsageError naming it. Also a
/// UsageError when --db is absent.
std::unique_ptr<Database> OpenDatabase(const Args& args, bool may_create);

/// Creates (or truncates) `path` as an empty file readable and writable by its owner only (0600),
/// for exports of patient data. UsageError naming the file when it cannot be created.
void CreateOwnerOnlyFile(const std::filesystem::path& path);

/// The audit actor: --by, else $USER, else "exobalance-cli". UsageError when --by is blank.
std::string Actor(const Args& args);

/// The patient with `code` (case-insensitive); UsageError naming the code when unknown.
Patient RequirePatient(const Database& db, const std::string& code);
/// The session with `id`; UsageError naming the id and the database when unknown.
SessionRecord RequireSession(const Database& db, int64_t id);

/// A ProtocolRecord of a parsed protocol and its JSON text (stored verbatim; the event rows
/// from ui/records, as the GUI stores them).
ProtocolRecord ToProtocolRecord(const Protocol& protocol, const std::string& json_text);

/// A comma-separated list of positive session ids ("1,2,3" or ranges "4-6"); UsageError.
std::vector<int64_t> ParseIdList(const std::string& option, const std::string& text);

/// JSON of the records (keys are the records.h member names; SI units).
nlohmann::json PatientJson(const Patient& p);
nlohmann::json ProtocolJson(const ProtocolRecord& p);
nlohmann::json SessionParamsJson(const SessionParams& p);
nlohmann::json SessionRecordJson(const SessionRecord& s);

}  // namespace exo::cli
