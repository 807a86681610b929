#pragma once
// The process database: the BDMG transitions the abnormal command recognizer learns from
// (paper §3, Table 3) and the PSO corrections the corrector learns from (§4), in an SQLite file
// of its own. Decision: training data are not clinical records, so they do not go into the
// clinic's database (database.h); the file has its own application_id ("EXOP") and its own
// numbered migrations (process_migrations, same mechanism as migrations.h: PRAGMA user_version
// counts the migrations applied; a released migration is never edited).

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/learn/dataset_sink.h"
#include "core/learn/process_sample.h"
#include "database/database_error.h"
#include "database/migrations.h"
#include "database/statement.h"

struct sqlite3;

namespace exo {

/// Process-database migrations, ascending by version.
std::span<const Migration> ProcessMigrations();

/// A collection run as stored.
struct DatasetRunRecord {
  int64_t id = 0;
  DatasetRunInfo info;
  std::string created_at;  ///< UTC, ISO 8601
};

/// A transition as stored: its row id, run and the dataset-wide episode key.
struct StoredTransition {
  int64_t id = 0;
  int64_t run_id = 0;
  ProcessSource source = ProcessSource::kEvaluation;
  ProcessSample sample;
  /// run_id · 2^32 + episode: unique across the file, the key of the train/test split
  int64_t EpisodeKey() const { return run_id * (int64_t{1} << 32) + sample.episode; }
};

/// A PSO result for one transition (paper §4.1).
struct CorrectionRecord {
  int64_t transition_id = 0;
  std::array<double, kExoJointCount> z{};  ///< corrected command, ExoJoint order, rad
  double objective = 0, r_b = 0, r_s = 0;  ///< f_z of Z and its terms
  double original_objective = 0;           ///< f_z of the BDMG command X
  int iterations = 0;
  int64_t evaluations = 0;
  bool terminated = false;  ///< reached the termination fitness
  uint64_t seed = 0;
  std::string recognizer;  ///< which recognizer scored it (file CRCs)
};

/// Per-source class balance of the stored data.
struct ProcessSourceSummary {
  ProcessSource source = ProcessSource::kEvaluation;
  int64_t runs = 0, episodes = 0, samples = 0;
  int64_t balance_samples = 0, imbalance_next = 0;    ///< balance set; g = 0
  int64_t compliance_samples = 0, overload_next = 0;  ///< compliance set; f above tolerance
  int64_t force_active = 0;                           ///< compliance set with a force at t
};

/// One connection to a process database. Opening creates the file if needed, refuses a file
/// that is not SQLite, belongs to another application (the clinic's database included) or was
/// written by a newer ExoBalance, then applies pending migrations. WAL, foreign keys on.
/// One thread at a time. Every failure throws DatabaseError naming the file.
class ProcessDatabase {
 public:
  /// SQLite application_id of process databases ("EXOP").
  static constexpr int32_t kApplicationId = 0x45584F50;

  explicit ProcessDatabase(const std::string& path);
  ~ProcessDatabase();
  ProcessDatabase(const ProcessDatabase&) = delete;
  ProcessDatabase& operator=(const ProcessDatabase&) = delete;

  const std::string& path() const noexcept { return path_; }
  int schema_version() const noexcept { return schema_version_; }
  Statement Prepare(std::string_view sql) const;
  void Exec(std::string_view sql) const;

  /// Adds a collection run; returns its id.
  int64_t InsertRun(const DatasetRunInfo& info);
  /// Stores samples of run `run_id` in one transaction.
  void InsertTransitions(int64_t run_id, std::span<const ProcessSample> samples);
  /// All runs, by id.
  std::vector<DatasetRunRecord> Runs() const;
  /// Transitions in any of the sets `sets_mask` (ProcessSampleSet bits), optionally of one
  /// source, ordered by id.
  std::vector<StoredTransition> LoadTransitions(uint32_t sets_mask = kBalanceSet | kComplianceSet,
                                                std::optional<ProcessSource> source = {}) const;
  /// Stores (or replaces) PSO results, in one transaction.
  void StoreCorrections(std::span<const CorrectionRecord> records);
  /// Every stored correction, by transition id.
  std::vector<CorrectionRecord> LoadCorrections() const;
  /// Class balance per source, ascending by source.
  std::vector<ProcessSourceSummary> Summary() const;

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
  int schema_version_ = 0;
};

/// DatasetSink writing to a process database: BeginRun inserts a run row, Write stores the
/// samples in one transaction per call. One thread at a time.
class SqliteDatasetSink final : public DatasetSink {
 public:
  explicit SqliteDatasetSink(ProcessDatabase& db) : db_(db) {}
  int64_t BeginRun(const DatasetRunInfo& info) override;
  /// Throws std::logic_error before BeginRun, DatabaseError on SQLite failures.
  void Write(std::span<const ProcessSample> samples) override;
  /// Every Write has committed already (WAL, synchronous NORMAL); nothing left to do.
  void Flush() override {}
  int64_t written() const { return written_; }

 private:
  ProcessDatabase& db_;
  int64_t run_ = 0;
  int64_t written_ = 0;
};

}  // namespace exo
