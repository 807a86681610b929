#pragma once
// Between the two forms of a protocol: core/sim's parsed Protocol (whose JSON is the
// authoritative definition) and the database's event rows (what the editor edits and the
// repository stores beside the JSON). No Qt.

#include <string>
#include <vector>

#include "core/sim/protocol.h"
#include "database/records.h"

namespace exo::ui {

/// The event rows of `protocol` (ranges as value + optional max, segments joined by '|').
std::vector<ProtocolEventRow> eventRows(const Protocol& protocol);

/// The protocol the rows describe. The direction is normalised here (the editor lets the
/// clinician type any non-zero vector). Throws ValidationError naming "events[i].<field>" for
/// a row core/sim cannot express (unknown names, zero direction), and what
/// Protocol::FromJson throws (std::invalid_argument) for limits core/sim checks.
Protocol protocolFromRows(const std::string& name, const std::string& description,
                          const std::string& source, const std::vector<ProtocolEventRow>& rows);

/// A record ready for ProtocolRepository: name, description, the JSON of `protocol` and rows
/// parsed back from that JSON (so the stored rows and the stored JSON say the same).
ProtocolRecord protocolRecord(const Protocol& protocol);

/// The "events[i].field" parts of a ValidationError field name: i (or -1) and field.
struct EventField {
  int index = -1;
  std::string field;
};
EventField splitEventField(const std::string& name);

}  // namespace exo::ui
