#pragma once
// One session as files: the sample columns of `export` (CSV and the JSON bundle) and how a
// column's value is read back by `import`. The JSON bundle ("format":
// "exobalance-session-export-1") holds everything a session stores, so `import` puts it into
// another database without loss: session record, parameters, samples (per column, plus their
// raw "ticks" and "flags"), events, metrics, the protocol's JSON and the patient (its code; name,
// birth year and notes only in an --identified export).

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/metrics/sample.h"

namespace exo::cli {

/// "format" of a bundle: this prefix and the version number.
inline constexpr std::string_view kBundleFormatPrefix = "exobalance-session-export-";
/// The bundle version this build writes and the newest it reads.
inline constexpr int kBundleVersion = 1;

/// One sample column of an export.
struct SampleColumn {
  std::string name;  ///< includes the unit suffix ("q_right_hip_rad")
  std::string unit;
  std::function<double(const Sample&)> value;       ///< numeric columns
  std::function<std::string(const Sample&)> text;   ///< set instead for non-numeric columns
  /// Reads the column's exported value back into a sample (null is NaN). Throws
  /// std::invalid_argument naming the column when the value has the wrong type.
  std::function<void(Sample&, const nlohmann::json&)> read;
};

/// The columns in table order; joint angles (q, q_ref, command) in degrees with `degrees`.
std::vector<SampleColumn> SampleColumns(bool degrees);

/// "right_thigh", ... "none" of a ForceLeg, and back (std::invalid_argument when unknown).
std::string_view ForceLegName(ForceLeg leg);
ForceLeg ParseForceLeg(std::string_view name);

/// A number for CSV (shortest round-trip form; "" for NaN).
std::string CsvNumber(double v);
/// A CSV field, quoted when it holds a comma, a quote or a line break.
std::string CsvField(const std::string& s);

}  // namespace exo::cli
