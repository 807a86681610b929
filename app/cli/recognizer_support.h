#pragma once
// Helpers shared by the dataset / recognizer / corrector subcommands.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/learn/supervised_training.h"
#include "database/process_database.h"

namespace exo::cli {

/// `git describe --always --dirty` of the source tree, or "unknown".
std::string CodeVersion();
/// CRC-32 of a file's bytes. Throws std::runtime_error naming the file if unreadable.
uint32_t FileCrc32(const std::string& path);
/// "0x1234abcd".
std::string Hex32(uint32_t v);
/// Default model directories (models/recognizer, models/corrector).
std::string DefaultRecognizerDir();
std::string DefaultCorrectorDir();
/// Transitions of `db` split into the samples and their episode keys.
struct LoadedTransitions {
  std::vector<StoredTransition> rows;
  std::vector<ProcessSample> samples;
  std::vector<int64_t> keys;
};
LoadedTransitions LoadAll(const ProcessDatabase& db, uint32_t sets);
/// {"accuracy", "precision", "recall", "test_samples"} (+ confusion counts); NaN → null.
nlohmann::json MetricsJson(const BinaryMetrics& m, bool with_counts = true);
/// A number or null when not finite.
nlohmann::json Number(double v);

}  // namespace exo::cli
