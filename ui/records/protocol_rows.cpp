#include "ui/records/protocol_rows.h"

#include <cmath>
#include <stdexcept>

#include "database/database_error.h"

namespace exo::ui {
namespace {

[[noreturn]] void fail(std::size_t i, const std::string& field, const std::string& what) {
  throw ValidationError("events[" + std::to_string(i) + "]." + field,
                        "protocol event " + std::to_string(i + 1) + ": " + what);
}

Segment parseSegment(const std::string& name, std::size_t i) {
  for (Segment s : {Segment::kRightThigh, Segment::kLeftThigh, Segment::kRightShank,
                    Segment::kLeftShank, Segment::kPelvis}) {
    if (name == SegmentName(s)) return s;
  }
  fail(i, "segment", "unknown segment '" + name + "'");
}

ExoJoint parseJoint(const std::string& name, std::size_t i) {
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    if (name == kExoJointKeys[j]) return static_cast<ExoJoint>(j);
    // the database also accepts model joint names such as right_hip_y
    if (name == std::string(kExoJointKeys[j]) + "_y") return static_cast<ExoJoint>(j);
  }
  fail(i, "trigger_joint", "'" + name + "' is not an exoskeleton joint (right_hip, left_hip, "
                           "right_knee, left_knee)");
}

}  // namespace

std::vector<ProtocolEventRow> eventRows(const Protocol& protocol) {
  std::vector<ProtocolEventRow> rows;
  rows.reserve(protocol.events.size());
  for (const PerturbationEvent& e : protocol.events) {
    ProtocolEventRow r;
    r.kind = PerturbationKindName(e.kind);
    r.trigger_kind = TriggerTypeName(e.trigger);
    switch (e.trigger) {
      case TriggerType::kTime:
        r.trigger_value = e.at_lo_s;
        if (e.at_hi_s != e.at_lo_s) r.trigger_value_max = e.at_hi_s;
        break;
      case TriggerType::kPhase:
        r.trigger_value = e.phase;
        r.trigger_cycle = e.cycle;
        break;
      case TriggerType::kJointAngle:
        r.trigger_value = e.flexion_rad;
        r.trigger_rising = e.rising;
        r.trigger_joint = std::string(kExoJointKeys[static_cast<std::size_t>(e.joint)]);
        break;
    }
    r.segment.clear();
    for (Segment s : e.segments) {
      if (!r.segment.empty()) r.segment += '|';
      r.segment += SegmentName(s);
    }
    r.magnitude_n = e.magnitude_lo_n;
    if (e.magnitude_hi_n != e.magnitude_lo_n) r.magnitude_max_n = e.magnitude_hi_n;
    r.direction = {e.direction.x(), e.direction.y(), e.direction.z()};
    r.duration_s = e.duration_s;
    rows.push_back(r);
  }
  return rows;
}

Protocol protocolFromRows(const std::string& name, const std::string& description,
                          const std::string& source, const std::vector<ProtocolEventRow>& rows) {
  Protocol p;
  p.name = name;
  p.description = description;
  p.source = source;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ProtocolEventRow& r = rows[i];
    PerturbationEvent e;
    if (r.kind == "push") {
      e.kind = PerturbationKind::kPush;
    } else if (r.kind == "interaction") {
      e.kind = PerturbationKind::kInteraction;
    } else {
      fail(i, "kind", "unknown kind '" + r.kind + "'");
    }
    if (r.trigger_kind == "time") {
      e.trigger = TriggerType::kTime;
      e.at_lo_s = r.trigger_value;
      e.at_hi_s = r.trigger_value_max.value_or(r.trigger_value);
    } else if (r.trigger_kind == "phase") {
      e.trigger = TriggerType::kPhase;
      e.phase = r.trigger_value;
      e.cycle = r.trigger_cycle;
    } else if (r.trigger_kind == "joint_angle") {
      e.trigger = TriggerType::kJointAngle;
      e.joint = parseJoint(r.trigger_joint, i);
      e.flexion_rad = r.trigger_value;
      e.rising = r.trigger_rising;
    } else {
      fail(i, "trigger_kind", "unknown trigger '" + r.trigger_kind + "'");
    }
    for (std::size_t start = 0; start <= r.segment.size();) {
      const std::size_t bar = r.segment.find('|', start);
      const std::size_t end = bar == std::string::npos ? r.segment.size() : bar;
      e.segments.push_back(parseSegment(r.segment.substr(start, end - start), i));
      if (bar == std::string::npos) break;
      start = bar + 1;
    }
    e.magnitude_lo_n = r.magnitude_n;
    e.magnitude_hi_n = r.magnitude_max_n.value_or(r.magnitude_n);
    const Eigen::Vector3d d(r.direction[0], r.direction[1], r.direction[2]);
    if (!(d.norm() > 1e-9) || !d.allFinite()) {
      fail(i, "direction", "the force direction must not be zero");
    }
    e.direction = d.normalized();
    e.duration_s = r.duration_s;
    p.events.push_back(e);
  }
  // core/sim checks its own limits on the JSON it will load
  return Protocol::FromJson(p.ToJson(), "'" + name + "'");
}

ProtocolRecord protocolRecord(const Protocol& protocol) {
  ProtocolRecord r;
  r.name = protocol.name;
  r.description = protocol.description;
  r.json = protocol.ToJson();
  r.events = eventRows(Protocol::FromJson(r.json, "'" + protocol.name + "'"));
  return r;
}

EventField splitEventField(const std::string& name) {
  EventField f;
  if (name.rfind("events[", 0) == 0) {
    const std::size_t close = name.find(']');
    if (close != std::string::npos) {
      f.index = std::stoi(name.substr(7, close - 7));
      if (close + 2 <= name.size()) f.field = name.substr(close + 2);
      return f;
    }
  }
  f.field = name;
  return f;
}

}  // namespace exo::ui
