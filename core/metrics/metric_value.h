#pragma once
// A named scalar result, as the database stores session metrics (one name/value/unit row each).

#include <string>

namespace exo {

/// One metric row. `name` is stable across versions (reports and the database query by name);
/// `unit` is an SI unit string ("s", "rad", "N", "N s", "m", "m/s", "%"), "count" or "samples".
struct MetricValue {
  std::string name;
  double value = 0;
  std::string unit;

  bool operator==(const MetricValue&) const = default;
};

}  // namespace exo
