#include "core/sim/protocol.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace exo {
namespace {

using nlohmann::json;

constexpr const char* kSegmentNames[] = {"right_thigh", "left_thigh", "right_shank", "left_shank",
                                         "pelvis"};
constexpr const char* kTriggerNames[] = {"time", "phase", "joint_angle"};
constexpr const char* kKindNames[] = {"push", "interaction"};

struct Where {
  const std::string& origin;
  std::size_t event;
  [[noreturn]] void Fail(const std::string& field, const std::string& problem) const {
    throw std::invalid_argument("protocol " + origin + ", event " + std::to_string(event) +
                                ", field '" + field + "': " + problem);
  }
};

double Number(const json& j, const char* key, const Where& w) {
  if (!j.contains(key)) w.Fail(key, "missing");
  if (!j[key].is_number()) w.Fail(key, "expected a number, got " + j[key].dump());
  return j[key].get<double>();
}

// an optional string; another type is an error (json::value() would throw a type_error that
// names neither the field nor the event)
std::string Text(const json& j, const char* key, const char* field, const char* fallback, const Where& w) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_string()) w.Fail(field, "expected a string, got " + j[key].dump());
  return j[key].get<std::string>();
}

// a number or a [lo, hi] range
void Range(const json& j, const char* key, const Where& w, double lo_limit, double hi_limit,
           double* lo, double* hi) {
  if (!j.contains(key)) w.Fail(key, "missing");
  const json& v = j[key];
  if (v.is_number()) {
    *lo = *hi = v.get<double>();
  } else if (v.is_array() && v.size() == 2 && v[0].is_number() && v[1].is_number()) {
    *lo = v[0].get<double>();
    *hi = v[1].get<double>();
  } else {
    w.Fail(key, "expected a number or [min, max], got " + v.dump());
  }
  if (!(*lo <= *hi) || *lo < lo_limit || *hi > hi_limit) {
    std::ostringstream s;
    s << "value " << v.dump() << " out of range [" << lo_limit << ", " << hi_limit << "]";
    w.Fail(key, s.str());
  }
}

template <typename E, std::size_t N>
E Enum(const std::string& text, const char* const (&names)[N], const char* field, const Where& w) {
  for (std::size_t i = 0; i < N; ++i) {
    if (text == names[i]) return static_cast<E>(i);
  }
  std::string expected;
  for (std::size_t i = 0; i < N; ++i) expected += std::string(i ? ", " : "") + names[i];
  w.Fail(field, "unknown value '" + text + "', expected one of " + expected);
}

PerturbationEvent ParseEvent(const json& j, const Where& w) {
  if (!j.is_object()) w.Fail("(event)", "expected an object");
  PerturbationEvent e;
  if (!j.contains("trigger") || !j["trigger"].is_object()) w.Fail("trigger", "missing object");
  const json& t = j["trigger"];
  if (!t.contains("type") || !t["type"].is_string()) w.Fail("trigger.type", "missing string");
  e.trigger = Enum<TriggerType>(t["type"].get<std::string>(), kTriggerNames, "trigger.type", w);
  switch (e.trigger) {
    case TriggerType::kTime:
      Range(t, "at_s", w, 0, 1e5, &e.at_lo_s, &e.at_hi_s);
      break;
    case TriggerType::kPhase:
      e.cycle = static_cast<int>(Number(t, "cycle", w));
      e.phase = Number(t, "phase", w);
      if (e.cycle < 0) w.Fail("trigger.cycle", "must be >= 0");
      if (e.phase < 0 || e.phase >= 1) w.Fail("trigger.phase", "must be in [0, 1)");
      break;
    case TriggerType::kJointAngle: {
      if (!t.contains("joint") || !t["joint"].is_string()) w.Fail("trigger.joint", "missing");
      const std::string name = t["joint"].get<std::string>();
      bool found = false;
      for (std::size_t i = 0; i < kExoJointCount; ++i) {
        if (name == kExoJointKeys[i]) {
          e.joint = static_cast<ExoJoint>(i);
          found = true;
        }
      }
      if (!found) w.Fail("trigger.joint", "unknown joint '" + name + "', expected right_hip, left_hip, right_knee or left_knee");
      e.flexion_rad = Number(t, "flexion_rad", w);
      if (std::abs(e.flexion_rad) > 2.5) w.Fail("trigger.flexion_rad", "must be within ±2.5 rad");
      const std::string dir = Text(t, "direction", "trigger.direction", "rising", w);
      if (dir != "rising" && dir != "falling") w.Fail("trigger.direction", "expected rising or falling");
      e.rising = dir == "rising";
      break;
    }
  }
  if (!j.contains("segment")) w.Fail("segment", "missing");
  const json& seg = j["segment"];
  if (seg.is_string()) {
    e.segments.push_back(Enum<Segment>(seg.get<std::string>(), kSegmentNames, "segment", w));
  } else if (seg.is_array() && !seg.empty()) {
    for (const json& s : seg) {
      if (!s.is_string()) w.Fail("segment", "expected segment names");
      e.segments.push_back(Enum<Segment>(s.get<std::string>(), kSegmentNames, "segment", w));
    }
  } else {
    w.Fail("segment", "expected a name or a non-empty list of names");
  }
  e.kind = Enum<PerturbationKind>(Text(j, "kind", "kind", "push", w), kKindNames, "kind", w);
  Range(j, "magnitude_n", w, 0, 1000, &e.magnitude_lo_n, &e.magnitude_hi_n);
  if (j.contains("direction")) {
    const json& d = j["direction"];
    if (!d.is_array() || d.size() != 3 || !d[0].is_number() || !d[1].is_number() || !d[2].is_number()) {
      w.Fail("direction", "expected [x, y, z]");
    }
    e.direction = Eigen::Vector3d(d[0].get<double>(), d[1].get<double>(), d[2].get<double>());
    if (e.direction.norm() < 1e-9) w.Fail("direction", "must not be the zero vector");
    e.direction.normalize();
  }
  e.duration_s = j.contains("duration_s") ? Number(j, "duration_s", w) : e.duration_s;
  if (e.duration_s == 0 || e.duration_s > 600) w.Fail("duration_s", "must be in (0, 600] s, or -1 for until released");
  if (e.kind == PerturbationKind::kInteraction) {
    for (Segment s : e.segments) {
      if (s == Segment::kPelvis) w.Fail("segment", "an interaction force acts on a thigh or shank, not the pelvis");
    }
  }
  return e;
}

}  // namespace

const char* SegmentName(Segment s) { return kSegmentNames[static_cast<int>(s)]; }
const char* TriggerTypeName(TriggerType t) { return kTriggerNames[static_cast<int>(t)]; }
const char* PerturbationKindName(PerturbationKind k) { return kKindNames[static_cast<int>(k)]; }

Protocol Protocol::FromJson(const std::string& text, const std::string& origin) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw std::invalid_argument("protocol " + origin + " is not valid JSON: " + e.what());
  }
  if (!doc.is_object()) throw std::invalid_argument("protocol " + origin + ": expected a JSON object");
  const auto field = [&](const char* key) -> std::string {
    if (!doc.contains(key)) return "";
    if (!doc[key].is_string()) {
      throw std::invalid_argument("protocol " + origin + ": field '" + key + "' must be a string, got " +
                                  doc[key].dump());
    }
    return doc[key].get<std::string>();
  };
  Protocol p;
  p.name = field("name");
  if (p.name.empty()) throw std::invalid_argument("protocol " + origin + ": field 'name' is missing or empty");
  p.description = field("description");
  p.source = field("source");
  if (!doc.contains("events") || !doc["events"].is_array()) {
    throw std::invalid_argument("protocol " + origin + ": field 'events' must be a list");
  }
  for (std::size_t i = 0; i < doc["events"].size(); ++i) {
    p.events.push_back(ParseEvent(doc["events"][i], Where{origin, i}));
  }
  if (p.events.size() > PerturbationScheduler::kMaxEvents) {
    throw std::invalid_argument("protocol " + origin + ": at most " +
                                std::to_string(PerturbationScheduler::kMaxEvents) + " events");
  }
  return p;
}

Protocol Protocol::Load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open protocol file '" + path + "'");
  std::stringstream s;
  s << in.rdbuf();
  return FromJson(s.str(), "'" + path + "'");
}

std::string Protocol::ToJson() const {
  json doc = {{"name", name}, {"description", description}, {"source", source}};
  json events = json::array();
  for (const PerturbationEvent& e : this->events) {
    json t = {{"type", TriggerTypeName(e.trigger)}};
    if (e.trigger == TriggerType::kTime) {
      t["at_s"] = e.at_lo_s == e.at_hi_s ? json(e.at_lo_s) : json::array({e.at_lo_s, e.at_hi_s});
    } else if (e.trigger == TriggerType::kPhase) {
      t["cycle"] = e.cycle;
      t["phase"] = e.phase;
    } else {
      t["joint"] = std::string(kExoJointKeys[static_cast<int>(e.joint)]);
      t["flexion_rad"] = e.flexion_rad;
      t["direction"] = e.rising ? "rising" : "falling";
    }
    json segs = json::array();
    for (Segment s : e.segments) segs.push_back(SegmentName(s));
    events.push_back({{"trigger", t},
                      {"segment", segs.size() == 1 ? segs[0] : segs},
                      {"kind", PerturbationKindName(e.kind)},
                      {"magnitude_n", e.magnitude_lo_n == e.magnitude_hi_n
                                          ? json(e.magnitude_lo_n)
                                          : json::array({e.magnitude_lo_n, e.magnitude_hi_n})},
                      {"direction", {e.direction.x(), e.direction.y(), e.direction.z()}},
                      {"duration_s", e.duration_s}});
  }
  doc["events"] = events;
  return doc.dump(2);
}

PerturbationScheduler::PerturbationScheduler(const Protocol& protocol) {
  if (protocol.events.size() > kMaxEvents) {
    throw std::invalid_argument("protocol '" + protocol.name + "' has more than " +
                                std::to_string(kMaxEvents) + " events");
  }
  for (const PerturbationEvent& e : protocol.events) events_.push_back({e});
  Reset(0);
}

void PerturbationScheduler::Reset(uint64_t seed) {
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ull);
  for (ResolvedPerturbation& r : events_) {
    const PerturbationEvent& e = r.event;
    std::uniform_real_distribution<double> mag(e.magnitude_lo_n, e.magnitude_hi_n);
    std::uniform_real_distribution<double> at(e.at_lo_s, e.at_hi_s);
    std::uniform_int_distribution<std::size_t> seg(0, e.segments.size() - 1);
    r.magnitude_n = mag(rng);
    r.at_s = at(rng);
    r.segment = e.segments[seg(rng)];
    r.fired = false;
    r.fired_at_s = -1;
  }
  have_last_ = false;
}

std::size_t PerturbationScheduler::Update(double t_s, double cycles,
                                          const std::array<double, kExoJointCount>& flexion,
                                          std::array<std::size_t, kMaxEvents>& fired) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < events_.size(); ++i) {
    ResolvedPerturbation& r = events_[i];
    if (r.fired) continue;
    const PerturbationEvent& e = r.event;
    bool now = false;
    switch (e.trigger) {
      case TriggerType::kTime:
        now = t_s >= r.at_s;
        break;
      case TriggerType::kPhase:
        now = cycles >= e.cycle + e.phase;
        break;
      case TriggerType::kJointAngle: {
        if (!have_last_) break;
        const double before = last_flexion_[static_cast<int>(e.joint)];
        const double after = flexion[static_cast<int>(e.joint)];
        now = e.rising ? (before < e.flexion_rad && after >= e.flexion_rad)
                       : (before > e.flexion_rad && after <= e.flexion_rad);
        break;
      }
    }
    if (now) {
      r.fired = true;
      r.fired_at_s = t_s;
      fired[n++] = i;
    }
  }
  last_flexion_ = flexion;
  have_last_ = true;
  return n;
}

}  // namespace exo
