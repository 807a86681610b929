#pragma once
// Where the process-data collector hands its transitions (DESIGN.md dependency rule: core/learn
// knows no SQLite; database::SqliteDatasetSink writes the process database, tests keep them in
// memory).

#include <cstdint>
#include <span>
#include <string>

#include "core/learn/process_sample.h"

namespace exo {

/// Description of one collection run (one source, one policy file).
struct DatasetRunInfo {
  ProcessSource source = ProcessSource::kEvaluation;
  std::string policy_path;    ///< BDMG policy file rolled out
  uint32_t policy_crc32 = 0;  ///< CRC-32 of that file's bytes (which version was used)
  bool stochastic = false;    ///< actions sampled from the Gaussian (training) or its mean
  int balance_period = 0;     ///< steps between balance-set samples (0: none)
  int compliance_period = 0;  ///< steps between compliance-set samples (0: none)
  uint64_t seed = 0;
  std::string code_version;  ///< git commit of the collector
  std::string note;          ///< free text (e.g. "stage 2 policy missing: used stage 1's")
};

/// Receives transitions. Offline (not the control thread): may block, allocate and throw.
/// One thread at a time.
class DatasetSink {
 public:
  virtual ~DatasetSink() = default;
  /// Starts a run; the following samples belong to it until the next BeginRun. Returns the
  /// run's id (unique within the sink).
  virtual int64_t BeginRun(const DatasetRunInfo& info) = 0;
  /// Stores samples of the current run. Throws std::runtime_error (or a subclass) on failure.
  virtual void Write(std::span<const ProcessSample> samples) = 0;
  /// Makes everything written so far durable.
  virtual void Flush() = 0;
};

}  // namespace exo
