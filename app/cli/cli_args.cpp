#include "app/cli/cli_args.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "app/cli/command_table.h"

namespace exo::cli {

Args::Args(const std::vector<std::string>& argv, const std::set<std::string>& known,
           const std::set<std::string>& flags) {
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + a + "'");
    const std::string name = a.substr(2);
    if (flags.count(name)) {
      flags_.insert(name);
      continue;
    }
    if (!known.count(name)) {
      std::string list;
      for (const auto& k : known) list += " --" + k;
      for (const auto& f : flags) list += " --" + f;
      throw UsageError("unknown option '" + a + "'; options:" + list);
    }
    if (i + 1 >= argv.size()) throw UsageError("option '" + a + "' needs a value");
    values_[name] = argv[++i];
  }
}

Args::Args(const std::vector<std::string>& argv, const CommandSpec& spec) {
  const std::string usage = "\nusage: " + std::string(ProgramName(spec.program)) + " " + Synopsis(spec);
  auto find = [&](const std::string& name) -> const OptionSpec* {
    for (const OptionSpec& o : spec.options) {
      if (o.name == name) return &o;
    }
    return nullptr;
  };
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.rfind("--", 0) != 0 || a.size() == 2) {
      if (positionals_.size() >= spec.max_positionals) {
        throw UsageError("unexpected argument '" + a + "'" + usage);
      }
      positionals_.push_back(a);
      continue;
    }
    const std::string name = a.substr(2);
    const OptionSpec* o = find(name);
    if (o == nullptr) throw UsageError("unknown option '" + a + "'" + usage);
    if (o->value.empty()) {
      flags_.insert(name);
      continue;
    }
    if (i + 1 >= argv.size()) throw UsageError("option '" + a + "' needs a value (" + o->value + ")");
    if (values_.count(name)) throw UsageError("option '" + a + "' is given twice");
    values_[name] = argv[++i];
  }
  for (const OptionSpec& o : spec.options) {
    if (o.required && !values_.count(o.name)) {
      throw UsageError("--" + o.name + " " + o.value + " is required" + usage);
    }
  }
  if (positionals_.size() < spec.min_positionals) {
    throw UsageError("missing argument: " + spec.positionals + usage);
  }
}

std::string Args::String(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

std::optional<std::string> Args::Optional(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

double Args::Number(const std::string& name, double fallback, double lo, double hi) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || *end != '\0' || errno != 0 || !std::isfinite(v)) {
    throw UsageError("--" + name + " expects a number, got '" + it->second + "'");
  }
  if (v < lo || v > hi) {
    std::ostringstream s;
    s << "--" << name << " " << it->second << " is out of range [" << lo << ", " << hi << "]";
    throw UsageError(s.str());
  }
  return v;
}

long long Args::Integer(const std::string& name, long long fallback, long long lo, long long hi) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(it->second.c_str(), &end, 10);
  if (end == it->second.c_str() || *end != '\0' || errno != 0) {
    throw UsageError("--" + name + " expects an integer, got '" + it->second + "'");
  }
  if (v < lo || v > hi) {
    throw UsageError("--" + name + " " + it->second + " is out of range [" + std::to_string(lo) +
                     ", " + std::to_string(hi) + "]");
  }
  return v;
}

app::WearerChoice WearerOption(const Args& args) {
  const std::string w = args.String("wearer", "auto");
  if (w == "auto") return app::WearerChoice::kAuto;
  if (w == "reference") return app::WearerChoice::kReference;
  if (w == "bdmg") return app::WearerChoice::kBdmg;
  throw UsageError("--wearer must be auto, reference or bdmg, got '" + w + "'");
}

app::TrajectoryChoice TrajectoryOption(const Args& args) {
  const std::string t = args.String("trajectory", "learned");
  if (t != "learned" && t != "clip") {
    throw UsageError("--trajectory must be learned or clip, got '" + t + "'");
  }
  return app::ParseTrajectoryChoice(t);
}

double StrengthOption(const Args& args, double fallback_share) {
  return args.Number("strength", 100 * fallback_share, 0, 100) / 100;
}

}  // namespace exo::cli
