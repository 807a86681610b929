// exobalance-cli dtw A B [--column NAME] [--window N] [--json]
//
// The DTW distance (core/metrics/dtw.h, the one definition) between two series read from files:
// one number per line, or, with --column, the named column of a CSV file with a header row (as
// `export --format csv` writes). Blank lines are skipped; anything else that is not a finite
// number is refused with the file and line. --window: Sakoe-Chiba half-width in samples (widened
// to the length difference when smaller; the used width is printed). --json prints
// {"distance": D, "window": W or null, "path_length": pairs on the path}.

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>

#include <nlohmann/json.hpp>

#include "app/cli/cli_args.h"
#include "app/cli/clinic_commands.h"
#include "app/cli/command_table.h"
#include "core/metrics/dtw.h"

namespace exo::cli {
namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// one CSV field list; fields may be quoted ("a,b" and "" inside)
std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  for (std::string& f : fields) f = Trim(f);
  return fields;
}

double ParseValue(const std::string& text, const std::string& where) {
  const std::string t = Trim(text);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE || !std::isfinite(v)) {
    throw UsageError(where + ": '" + t + "' is not a number");
  }
  return v;
}

std::vector<double> ReadSeries(const std::string& path, const std::optional<std::string>& column) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError("cannot read '" + path + "'");
  std::vector<double> values;
  std::string line;
  std::size_t line_no = 0;
  std::optional<std::size_t> index;  // of --column, once the header is read
  std::size_t header_fields = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (Trim(line).empty()) continue;
    const std::string where = path + " line " + std::to_string(line_no);
    if (!column) {
      try {
        values.push_back(ParseValue(line, where));
      } catch (const UsageError& e) {
        const bool header = line_no == 1 || values.empty();
        throw UsageError(std::string(e.what()) +
                         (header && line.find(',') != std::string::npos
                              ? " (a CSV file needs --column NAME)"
                              : ""));
      }
      continue;
    }
    const std::vector<std::string> fields = SplitCsv(line);
    if (!index) {
      header_fields = fields.size();
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (fields[i] == *column) index = i;
      }
      if (!index) {
        std::string names;
        for (const std::string& f : fields) names += (names.empty() ? "" : ", ") + f;
        throw UsageError("--column '" + *column + "' is not a column of " + path +
                         " (its header: " + names + ")");
      }
      continue;
    }
    if (fields.size() != header_fields) {
      throw UsageError(where + " has " + std::to_string(fields.size()) + " fields, the header " +
                       std::to_string(header_fields));
    }
    values.push_back(ParseValue(fields[*index], where + ", column " + *column));
  }
  if (in.bad()) throw UsageError("reading '" + path + "' failed");
  if (column && !index) throw UsageError(path + " is empty: no header with column '" + *column + "'");
  if (values.empty()) throw UsageError(path + " holds no numbers");
  return values;
}

}  // namespace

int DtwCommand(const std::vector<std::string>& argv) {
  const Args args(argv, *FindCommandSpec("dtw", ""));
  const std::vector<std::string>& files = args.Positionals();
  const std::optional<std::string> column = args.Optional("column");
  std::optional<std::size_t> window;
  if (args.Has("window")) {
    window = static_cast<std::size_t>(args.Integer("window", 0, 0, std::numeric_limits<int>::max()));
  }
  const std::vector<double> a = ReadSeries(files[0], column);
  const std::vector<double> b = ReadSeries(files[1], column);
  const DtwResult r = Dtw(a, b, window);
  if (args.Flag("json")) {
    nlohmann::json j;
    j["distance"] = r.distance;
    j["window"] = r.window ? nlohmann::json(*r.window) : nlohmann::json();
    j["path_length"] = r.path_length;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "distance " << r.distance << " (" << a.size() << " and " << b.size()
              << " samples, window " << (r.window ? std::to_string(*r.window) : "none")
              << ", path of " << r.path_length << " pairs)\n";
  }
  return 0;
}

}  // namespace exo::cli
