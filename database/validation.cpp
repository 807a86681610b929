#include "database/validation.h"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <initializer_list>
#include <string>

#include "core/gait/joints.h"
#include "database/database_error.h"

namespace exo {

namespace {

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", value);
  return text;
}

// "patient height_m = 3.1 is outside [0.5, 2.5] m"
void CheckRange(const char* record, const std::string& field, double value, double lo, double hi,
                const char* unit) {
  if (!(value >= lo && value <= hi)) {  // also refuses NaN
    std::string message = std::string(record) + " " + field + " = " + Number(value) +
                          " is outside [" + Number(lo) + ", " + Number(hi) + "]";
    if (unit[0] != '\0') {
      message += std::string(" ") + unit;
    }
    throw ValidationError(field, message);
  }
}

bool IsBlank(std::string_view text) {
  return text.find_first_not_of(" \t\r\n") == std::string_view::npos;
}

bool HasSurroundingBlanks(std::string_view text) {
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  return !text.empty() && (blank(text.front()) || blank(text.back()));
}

bool IsOneOf(std::string_view value, std::initializer_list<std::string_view> names) {
  for (std::string_view name : names) {
    if (value == name) {
      return true;
    }
  }
  return false;
}

std::string EventPrefix(std::size_t index) { return "events[" + std::to_string(index) + "]."; }

[[noreturn]] void EventError(std::size_t index, const char* field, const std::string& what) {
  const std::string name = EventPrefix(index) + field;
  throw ValidationError(name, "protocol " + name + " " + what);
}

void CheckEventRange(std::size_t index, const char* field, double value, double lo, double hi,
                     const char* unit) {
  CheckRange("protocol", EventPrefix(index) + field, value, lo, hi, unit);
}

bool IsSegmentName(std::string_view name) {
  return IsOneOf(name, {"left_thigh", "right_thigh", "left_shank", "right_shank", "pelvis"});
}

bool IsJointName(std::string_view name) {
  for (std::string_view key : kExoJointKeys) {
    if (key == name) {
      return true;
    }
  }
  for (std::string_view joint : kJointNames) {
    if (joint == name) {
      return true;
    }
  }
  return false;
}

void CheckEvent(const ProtocolEventRow& e, std::size_t i) {
  if (!IsOneOf(e.kind, {"push", "interaction"})) {
    EventError(i, "kind", "= '" + e.kind + "' is not one of push, interaction");
  }
  if (!IsOneOf(e.trigger_kind, {"time", "phase", "joint_angle"})) {
    EventError(i, "trigger_kind",
               "= '" + e.trigger_kind + "' is not one of time, phase, joint_angle");
  }
  if (e.trigger_kind == "time") {
    CheckEventRange(i, "trigger_value", e.trigger_value, 0, limits::kMaxTriggerTimeS, "s");
    if (e.trigger_value_max) {
      CheckEventRange(i, "trigger_value_max", *e.trigger_value_max, e.trigger_value,
                      limits::kMaxTriggerTimeS, "s");
    }
  } else if (e.trigger_value_max) {
    EventError(i, "trigger_value_max", "must be unset for a " + e.trigger_kind + " trigger");
  }
  if (e.trigger_kind == "phase") {
    if (!(e.trigger_value >= 0 && e.trigger_value < 1)) {
      EventError(i, "trigger_value",
                 "= " + Number(e.trigger_value) + " is outside [0, 1) (gait phase)");
    }
    CheckEventRange(i, "trigger_cycle", e.trigger_cycle, 0, limits::kMaxGaitCycles, "");
  }
  if (e.trigger_kind == "joint_angle") {
    CheckEventRange(i, "trigger_value", e.trigger_value, -limits::kMaxJointTriggerRad,
                    limits::kMaxJointTriggerRad, "rad");
    if (!IsJointName(e.trigger_joint)) {
      EventError(i, "trigger_joint",
                 "= '" + e.trigger_joint +
                     "' is not a joint (an exoskeleton joint such as right_hip, or a model "
                     "joint such as right_hip_y)");
    }
  } else if (!e.trigger_joint.empty()) {
    EventError(i, "trigger_joint",
               "= '" + e.trigger_joint + "' must be empty for a " + e.trigger_kind + " trigger");
  }
  for (std::size_t start = 0;;) {
    const std::size_t bar = e.segment.find('|', start);
    const std::size_t length = bar == std::string::npos ? std::string::npos : bar - start;
    if (!IsSegmentName(std::string_view(e.segment).substr(start, length))) {
      EventError(i, "segment",
                 "= '" + e.segment +
                     "' is not one of left_thigh, right_thigh, left_shank, right_shank, pelvis "
                     "(alternatives separated by '|')");
    }
    if (bar == std::string::npos) {
      break;
    }
    start = bar + 1;
  }
  if (!(e.magnitude_n > 0 && e.magnitude_n <= limits::kMaxPerturbationN)) {
    EventError(i, "magnitude_n",
               "= " + Number(e.magnitude_n) + " is outside (0, " +
                   Number(limits::kMaxPerturbationN) + "] N");
  }
  if (e.magnitude_max_n) {
    CheckEventRange(i, "magnitude_max_n", *e.magnitude_max_n, e.magnitude_n,
                    limits::kMaxPerturbationN, "N");
  }
  const double norm = std::sqrt(e.direction[0] * e.direction[0] + e.direction[1] * e.direction[1] +
                                e.direction[2] * e.direction[2]);
  if (!(std::abs(norm - 1) <= limits::kUnitTolerance)) {
    EventError(i, "direction",
               "(" + Number(e.direction[0]) + ", " + Number(e.direction[1]) + ", " +
                   Number(e.direction[2]) + ") has length " + Number(norm) +
                   ", expected a unit vector");
  }
  if (!(std::isfinite(e.duration_s) && e.duration_s != 0)) {
    EventError(
        i, "duration_s",
        "= " + Number(e.duration_s) + " is invalid: expected > 0 s, or < 0 for until released");
  }
}

}  // namespace

int CurrentUtcYear() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  return utc.tm_year + 1900;
}

void ValidatePatient(const Patient& p) {
  if (IsBlank(p.code)) {
    throw ValidationError("code", "patient code is empty; expected 1 to " +
                                      std::to_string(limits::kMaxCodeLength) + " characters");
  }
  if (p.code.size() > limits::kMaxCodeLength) {
    throw ValidationError(
        "code", "patient code '" + p.code + "' has " + std::to_string(p.code.size()) +
                    " characters; expected at most " + std::to_string(limits::kMaxCodeLength));
  }
  if (HasSurroundingBlanks(p.code)) {
    throw ValidationError("code", "patient code '" + p.code + "' starts or ends with a blank");
  }
  const int year = CurrentUtcYear();
  if (p.birth_year < limits::kMinBirthYear || p.birth_year > year) {
    throw ValidationError("birth_year", "patient birth_year = " + std::to_string(p.birth_year) +
                                            " is outside [" +
                                            std::to_string(limits::kMinBirthYear) + ", " +
                                            std::to_string(year) + "]");
  }
  CheckRange("patient", "height_m", p.height_m, limits::kMinHeightM, limits::kMaxHeightM, "m");
  CheckRange("patient", "weight_kg", p.weight_kg, limits::kMinWeightKg, limits::kMaxWeightKg, "kg");
  if (p.thigh_length_m) {
    CheckRange("patient", "thigh_length_m", *p.thigh_length_m, limits::kMinSegmentLengthM,
               limits::kMaxSegmentLengthM, "m");
  }
  if (p.shank_length_m) {
    CheckRange("patient", "shank_length_m", *p.shank_length_m, limits::kMinSegmentLengthM,
               limits::kMaxSegmentLengthM, "m");
  }
}

void ValidateProtocol(const ProtocolRecord& protocol) {
  if (IsBlank(protocol.name)) {
    throw ValidationError("name", "protocol name is empty");
  }
  if (HasSurroundingBlanks(protocol.name)) {
    throw ValidationError("name",
                          "protocol name '" + protocol.name + "' starts or ends with a blank");
  }
  if (IsBlank(protocol.json)) {
    throw ValidationError("json", "protocol '" + protocol.name +
                                      "': json is empty, expected the protocol file's text");
  }
  for (std::size_t i = 0; i < protocol.events.size(); ++i) {
    CheckEvent(protocol.events[i], i);
  }
}

void ValidateSessionParams(const SessionParams& s) {
  if (IsBlank(s.controller)) {
    throw ValidationError("controller", "session controller is empty");
  }
  if (s.duration_s.has_value() == s.gait_cycles.has_value()) {
    throw ValidationError("duration_s",
                          "session needs exactly one of duration_s and gait_cycles (" +
                              std::string(s.duration_s ? "both" : "neither") + " given)");
  }
  if (s.duration_s && !(*s.duration_s > 0 && *s.duration_s <= limits::kMaxDurationS)) {
    throw ValidationError("duration_s", "session duration_s = " + Number(*s.duration_s) +
                                            " is outside (0, " + Number(limits::kMaxDurationS) +
                                            "] s");
  }
  if (s.gait_cycles) {
    CheckRange("session", "gait_cycles", *s.gait_cycles, 1, limits::kMaxGaitCycles, "");
  }
  CheckRange("session", "walking_speed_mps", s.walking_speed_mps, 0, limits::kMaxWalkingSpeedMps,
             "m/s");
  CheckRange("session", "body_weight_support_pct", s.body_weight_support_pct, 0,
             limits::kMaxBodyWeightSupportPct, "%");
  CheckRange("session", "friction", s.friction, limits::kMinFriction, limits::kMaxFriction, "");
  CheckRange("session", "f_max_hip_n", s.f_max_hip_n, 0, limits::kMaxForceLimitN, "N");
  CheckRange("session", "f_max_knee_n", s.f_max_knee_n, 0, limits::kMaxForceLimitN, "N");
  CheckRange("session", "f_min_n", s.f_min_n, 0, limits::kMaxForceLimitN, "N");
  CheckRange("session", "safety_threshold_n", s.safety_threshold_n, 0, limits::kMaxForceLimitN,
             "N");
  const double f_max = s.f_max_hip_n < s.f_max_knee_n ? s.f_max_hip_n : s.f_max_knee_n;
  if (!(s.f_min_n < f_max)) {
    throw ValidationError(
        "f_min_n", "session f_min_n = " + Number(s.f_min_n) + " N must be below both f_max (hip " +
                       Number(s.f_max_hip_n) + " N, knee " + Number(s.f_max_knee_n) + " N)");
  }
}

void ValidateActor(std::string_view who) {
  if (IsBlank(who)) {
    throw ValidationError("who",
                          "the user making the change (who) is empty; the audit log "
                          "needs a name");
  }
}

}  // namespace exo
