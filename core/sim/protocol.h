#pragma once
// Perturbation protocols as data (DESIGN.md "A session, as data"): a JSON file with a list of
// events, each a trigger, a segment, a force and a duration. Format (all keys checked):
//
// { "name": "Experiment 1", "description": "...", "source": "paper §6",
//   "events": [
//     { "trigger": {"type": "joint_angle", "joint": "right_hip", "flexion_rad": 0.15,
//                   "direction": "rising"},          // clinical flexion, core/gait/joints.h
//       "segment": "right_thigh",                    // or a list: one is drawn per session
//       "kind": "interaction",                       // §5.2 strap model | "push"
//       "magnitude_n": 60,                           // or [min, max]: drawn per session
//       "direction": [0, 0, -1],                     // world unit vector (normalised on load)
//       "duration_s": 0.5 }                          // push only; -1 = until released
//   ] }
// Trigger types: {"type": "time", "at_s": 2.0 | [lo, hi]},
//                {"type": "phase", "cycle": 2, "phase": 0.3}   (cycle counted from 0),
//                {"type": "joint_angle", ...} as above.
// "push" applies a constant world force at the segment centre for duration_s; "interaction"
// starts the interaction-force model with F_r = magnitude, signed by `direction` along the
// segment's arc (a downward force on a raised thigh pushes it back).

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/gait/joints.h"

namespace exo {

enum class TriggerType { kTime, kPhase, kJointAngle };
/// Segments a perturbation can act on; the four legs match ForceLeg's numbering.
enum class Segment { kRightThigh = 0, kLeftThigh = 1, kRightShank = 2, kLeftShank = 3, kPelvis = 4 };
enum class PerturbationKind { kPush, kInteraction };

/// Stable names used in protocol files and the database.
const char* SegmentName(Segment s);
const char* TriggerTypeName(TriggerType t);
const char* PerturbationKindName(PerturbationKind k);

/// One event as written in the file (ranges not yet drawn).
struct PerturbationEvent {
  TriggerType trigger = TriggerType::kTime;
  double at_lo_s = 0, at_hi_s = 0;       ///< time trigger window, s
  int cycle = 0;                          ///< phase trigger: gait cycle index
  double phase = 0;                       ///< phase trigger: phase in [0, 1)
  ExoJoint joint = ExoJoint::kRightHip;   ///< joint-angle trigger
  double flexion_rad = 0;                 ///< joint-angle trigger threshold (clinical flexion)
  bool rising = true;                     ///< crossing direction
  std::vector<Segment> segments;          ///< one is drawn per session
  PerturbationKind kind = PerturbationKind::kPush;
  double magnitude_lo_n = 0, magnitude_hi_n = 0;  ///< N
  Eigen::Vector3d direction = Eigen::Vector3d(0, 0, -1);  ///< unit, world
  double duration_s = 0.2;                ///< push duration; < 0 until released
};

/// A perturbation protocol.
struct Protocol {
  std::string name;
  std::string description;
  std::string source;
  std::vector<PerturbationEvent> events;

  /// Parses protocol JSON. Throws std::invalid_argument naming `origin` (file or "<text>"),
  /// the event index, the field, the value and what was expected.
  static Protocol FromJson(const std::string& text, const std::string& origin = "<text>");
  /// Loads a protocol file; throws std::runtime_error if unreadable, as FromJson if invalid.
  static Protocol Load(const std::string& path);
  /// The JSON text of this protocol (round-trips through FromJson).
  std::string ToJson() const;
};

/// An event with its random choices drawn for one session.
struct ResolvedPerturbation {
  PerturbationEvent event;
  Segment segment = Segment::kRightThigh;
  double magnitude_n = 0;
  double at_s = 0;  ///< time trigger instant
  bool fired = false;
  double fired_at_s = -1;
};

/// Decides, tick by tick, which events fire. Reset draws the random choices from a seed, so a
/// session is reproducible. Update never allocates.
class PerturbationScheduler {
 public:
  static constexpr std::size_t kMaxEvents = 64;
  PerturbationScheduler() = default;
  /// Takes the protocol (at most kMaxEvents events; throws std::invalid_argument otherwise).
  explicit PerturbationScheduler(const Protocol& protocol);
  /// Draws the random choices and re-arms every event.
  void Reset(uint64_t seed);
  /// Checks triggers at time `t_s`, gait progress `cycles` (phase + completed cycles) and the
  /// clinical flexion angles of the exo joints; returns how many events fired now and writes
  /// their indices into `fired`.
  std::size_t Update(double t_s, double cycles, const std::array<double, kExoJointCount>& flexion,
                     std::array<std::size_t, kMaxEvents>& fired);
  const std::vector<ResolvedPerturbation>& Events() const { return events_; }
  bool Empty() const { return events_.empty(); }

 private:
  std::vector<ResolvedPerturbation> events_;
  std::array<double, kExoJointCount> last_flexion_{};
  bool have_last_ = false;
};

}  // namespace exo
