#include "app/cli/session_bundle.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace exo::cli {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double NumberOf(const nlohmann::json& v, const std::string& column) {
  if (v.is_null()) return kNaN;
  if (!v.is_number()) throw std::invalid_argument("column " + column + ": a value is not a number");
  return v.get<double>();
}

}  // namespace

std::string_view ForceLegName(ForceLeg leg) {
  switch (leg) {
    case ForceLeg::kNone: return "none";
    case ForceLeg::kRightThigh: return "right_thigh";
    case ForceLeg::kLeftThigh: return "left_thigh";
    case ForceLeg::kRightShank: return "right_shank";
    case ForceLeg::kLeftShank: return "left_shank";
  }
  return "none";
}

ForceLeg ParseForceLeg(std::string_view name) {
  for (ForceLeg leg : {ForceLeg::kNone, ForceLeg::kRightThigh, ForceLeg::kLeftThigh,
                       ForceLeg::kRightShank, ForceLeg::kLeftShank}) {
    if (ForceLegName(leg) == name) return leg;
  }
  throw std::invalid_argument("unknown force_leg '" + std::string(name) + "'");
}

std::vector<SampleColumn> SampleColumns(bool degrees) {
  const double a = degrees ? 180.0 / std::numbers::pi : 1.0;
  const std::string au = degrees ? "deg" : "rad";
  std::vector<SampleColumn> c;
  // a numeric column of a double member reached through `get`
  auto number = [&c](std::string name, std::string unit, auto get, double scale = 1.0) {
    c.push_back({name, unit, [get, scale](const Sample& s) { return get(s) * scale; }, {},
                 [get, scale, name](Sample& s, const nlohmann::json& v) {
                   get(s) = NumberOf(v, name) / scale;
                 }});
  };
  number("time_s", "s", [](auto& s) -> auto& { return s.time_s; });
  number("phase", "1", [](auto& s) -> auto& { return s.phase; });
  const std::pair<const char*, std::array<double, kExoJointCount> Sample::*> angles[] = {
      {"q", &Sample::q}, {"q_ref", &Sample::q_ref}, {"command", &Sample::command}};
  for (const auto& [prefix, member] : angles) {
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      number(std::string(prefix) + "_" + std::string(kExoJointKeys[e]) + "_" + au, au,
             [member, e](auto& s) -> auto& { return (s.*member)[e]; }, a);
    }
  }
  const std::pair<const char*, std::array<double, 2> Sample::*> points[] = {
      {"zmp", &Sample::zmp}, {"cop", &Sample::cop}, {"support_centre", &Sample::support_centre}};
  for (const auto& [prefix, member] : points) {
    for (int k = 0; k < 2; ++k) {
      number(std::string(prefix) + (k == 0 ? "_x_m" : "_y_m"), "m",
             [member, k](auto& s) -> auto& { return (s.*member)[k]; });
    }
  }
  number("zmp_support_scale", "1", [](auto& s) -> auto& { return s.zmp_support_scale; });
  // Table 11's gauge (the CoP of the sole pressure); empty / null when not finite
  number("cop_support_scale", "1", [](auto& s) -> auto& { return s.cop_support_scale; });
  number("zmp_margin_m", "m", [](auto& s) -> auto& { return s.zmp_margin_m; });
  number("xcom_margin_m", "m", [](auto& s) -> auto& { return s.xcom_margin_m; });
  c.push_back({"support_points", "count",
               [](const Sample& s) { return static_cast<double>(s.support_points); }, {},
               [](Sample& s, const nlohmann::json& v) {
                 s.support_points = static_cast<int>(NumberOf(v, "support_points"));
               }});
  number("pelvis_x_m", "m", [](auto& s) -> auto& { return s.pelvis_x_m; });
  number("pelvis_z_m", "m", [](auto& s) -> auto& { return s.pelvis_z_m; });
  const char* axes[] = {"force_x_n", "force_y_n", "force_z_n"};
  for (int k = 0; k < 3; ++k) {
    number(axes[k], "N", [k](auto& s) -> auto& { return s.force[k]; });
  }
  number("force_n", "N", [](auto& s) -> auto& { return s.force_n; });
  c.push_back({"force_leg", "segment", {},
               [](const Sample& s) { return std::string(ForceLegName(s.force_leg)); },
               [](Sample& s, const nlohmann::json& v) {
                 if (!v.is_string()) throw std::invalid_argument("column force_leg: not a name");
                 s.force_leg = ParseForceLeg(v.get<std::string>());
               }});
  const std::pair<const char*, uint32_t> flags[] = {
      {"balanced", kSampleBalanced},   {"zmp_inside", kSampleZmpInside},
      {"perturbed", kSamplePerturbed},
      {"fallen", kSampleFallen},       {"abnormal", kSampleAbnormal},
      {"corrected", kSampleCorrected}, {"safety_hold", kSampleSafetyHold},
      {"force_above_threshold", kSampleForceAboveThreshold}};
  for (const auto& [name, bit] : flags) {
    const std::string column = name;
    c.push_back({column, "0/1", [bit](const Sample& s) { return (s.flags & bit) ? 1.0 : 0.0; }, {},
                 [bit, column](Sample& s, const nlohmann::json& v) {
                   if (NumberOf(v, column) != 0) s.flags |= bit;
                 }});
  }
  return c;
}

std::string CsvNumber(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

}  // namespace exo::cli
