#include "app/cli/recognizer_support.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "core/install/data_dirs.h"
#include "core/nn/binary_io.h"

namespace exo::cli {

std::string CodeVersion() {
  // the source tree is the parent of the resources directory
  const std::string command =
      "git -C '" + exo::ResourceDir() + "/..' describe --always --dirty 2>/dev/null";
  std::string out;
  if (FILE* p = ::popen(command.c_str(), "r")) {
    char buffer[128];
    while (std::fgets(buffer, sizeof buffer, p)) out += buffer;
    ::pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out.empty() ? "unknown" : out;
}

uint32_t FileCrc32(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return Crc32(bytes);
}

std::string Hex32(uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08x", v);
  return b;
}

std::string DefaultRecognizerDir() { return exo::ModelsDir() + "/recognizer"; }
std::string DefaultCorrectorDir() { return exo::ModelsDir() + "/corrector"; }

LoadedTransitions LoadAll(const ProcessDatabase& db, uint32_t sets) {
  LoadedTransitions t;
  t.rows = db.LoadTransitions(sets);
  t.samples.reserve(t.rows.size());
  t.keys.reserve(t.rows.size());
  for (const StoredTransition& r : t.rows) {
    t.samples.push_back(r.sample);
    t.keys.push_back(r.EpisodeKey());
  }
  return t;
}

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json MetricsJson(const BinaryMetrics& m, bool with_counts) {
  nlohmann::json j = {{"accuracy", Number(m.Accuracy())},
                      {"precision", Number(m.Precision())},
                      {"recall", Number(m.Recall())},
                      {"test_samples", m.Total()}};
  if (with_counts) {
    j["abnormal_samples"] = m.tp + m.fn;
    j["confusion"] = {{"tp", m.tp}, {"fp", m.fp}, {"tn", m.tn}, {"fn", m.fn}};
  }
  return j;
}

}  // namespace exo::cli
