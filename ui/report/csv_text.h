#pragma once
// The text of one CSV cell, shared by the report CSVs (trial report, patient progress).

#include <charconv>
#include <cmath>
#include <string>

namespace exo::report {

/// A number with 6 significant digits; empty for NaN and infinities (a figure not measured).
inline std::string CsvNumber(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 6);
  return std::string(buf, r.ptr);
}

/// A text cell, quoted (RFC 4180) when it holds a comma, a quote or a line break.
inline std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

}  // namespace exo::report
