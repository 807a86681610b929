#include "core/gait/normative_gait.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace exo {

NormativeGait NormativeGait::LoadMot(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open normative gait table '" + path + "'");
  std::string line;
  while (std::getline(in, line) && line.rfind("endheader", 0) != 0) {
  }
  if (!std::getline(in, line)) {
    throw std::runtime_error("normative gait table '" + path + "' has no column header");
  }
  std::vector<std::string> names;
  {
    std::istringstream hs(line);
    for (std::string n; hs >> n;) names.push_back(n);
  }
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    double v;
    for (std::size_t i = 0; i < names.size() && ls >> v; ++i) cols[names[i]].push_back(v);
  }
  auto column = [&](const std::string& name, double sign) {
    auto it = cols.find(name);
    if (it == cols.end()) {
      throw std::runtime_error("normative gait table '" + path + "' has no column '" + name + "'");
    }
    std::vector<double> out = it->second;
    // the table's last row repeats the first (100 % of the cycle): drop it for circular use
    if (out.size() > 1) out.pop_back();
    for (double& x : out) x *= sign * M_PI / 180.0;
    return out;
  };
  NormativeGait g;
  g.right_hip_flexion = column("hip_flexion_r", 1);
  g.left_hip_flexion = column("hip_flexion_l", 1);
  g.right_knee_flexion = column("knee_angle_r", -1);
  g.left_knee_flexion = column("knee_angle_l", -1);
  return g;
}

double AlignedCorrelation(const std::vector<double>& a, const std::vector<double>& b, int* shift) {
  if (a.empty() || a.size() != b.size()) {
    throw std::invalid_argument("AlignedCorrelation: sizes differ or are zero");
  }
  const int n = static_cast<int>(a.size());
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / v.size();
  };
  const double ma = mean(a), mb = mean(b);
  double best = -2;
  for (int s = 0; s < n; ++s) {
    double sab = 0, saa = 0, sbb = 0;
    for (int i = 0; i < n; ++i) {
      const double da = a[i] - ma, db = b[(i + s) % n] - mb;
      sab += da * db;
      saa += da * da;
      sbb += db * db;
    }
    const double r = sab / std::sqrt(saa * sbb);
    if (r > best) {
      best = r;
      if (shift) *shift = s;
    }
  }
  return best;
}

}  // namespace exo
