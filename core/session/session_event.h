#pragma once
// Discrete things that happen in a session (DESIGN.md "A session, as data"). Plain value type
// with fixed storage, so the control tick can emit one without allocating.

#include <array>
#include <cstdint>
#include <cstring>
#include <string_view>

namespace exo {

/// Kind of a session event; the database stores the name from EventTypeName().
enum class EventType : uint8_t {
  kPerturbationStart, kPerturbationEnd, kAbnormalCommand, kCorrection, kFault, kEmergencyStop,
  kFall, kPause, kResume, kStop, kSafetyReaction, kInfo
};

/// Stable lower-case name of an event type ("perturbation_start", ...), used in the database.
constexpr std::string_view EventTypeName(EventType t) {
  constexpr std::string_view kNames[] = {
      "perturbation_start", "perturbation_end", "abnormal_command", "correction", "fault",
      "emergency_stop",     "fall",             "pause",            "resume",     "stop",
      "safety_reaction",    "info"};
  return kNames[static_cast<int>(t)];
}

/// One event. `code` and `value` are type specific (a fault code, a force in N, ...).
struct SessionEvent {
  double time_s = 0;
  EventType type = EventType::kInfo;
  int32_t code = 0;
  double value = 0;
  std::array<char, 96> message{};  ///< NUL-terminated, truncated to fit

  /// Builds an event; `text` is truncated to 95 characters. Never allocates.
  static SessionEvent Make(double time_s, EventType type, std::string_view text, int32_t code = 0,
                           double value = 0) {
    SessionEvent e;
    e.time_s = time_s;
    e.type = type;
    e.code = code;
    e.value = value;
    const std::size_t n = text.size() < e.message.size() - 1 ? text.size() : e.message.size() - 1;
    std::memcpy(e.message.data(), text.data(), n);
    e.message[n] = '\0';
    return e;
  }
  std::string_view Message() const { return std::string_view(message.data()); }
};

}  // namespace exo
