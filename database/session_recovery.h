#pragma once
// Finds sessions left 'running' by a recorder that died and marks them 'interrupted'.

#include <cstdint>
#include <string_view>
#include <vector>

namespace exo {

class Database;

/// Marks every 'running' session of `db` whose run lock (session_run_lock.h) nobody holds as
/// 'interrupted', with an audit row by `who` saying how many samples it kept. Returns their ids.
/// Called by Database when it opens; safe while other processes record. Throws DatabaseError.
std::vector<int64_t> MarkOrphanedSessionsInterrupted(const Database& db, std::string_view who);

}  // namespace exo
