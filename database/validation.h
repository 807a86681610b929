#pragma once
// Validation of user input before anything is written (DESIGN.md "Errors"). Each check throws
// ValidationError naming the record, field, value and the expected range; the limits are public
// so the GUI can configure its input widgets with the same numbers.

#include <string_view>

#include "database/records.h"

namespace exo {

/// Accepted ranges, inclusive unless stated. SI units.
namespace limits {
inline constexpr std::size_t kMaxCodeLength = 32;
inline constexpr int kMinBirthYear = 1900;  ///< up to the current UTC year
inline constexpr double kMinHeightM = 0.5, kMaxHeightM = 2.5;
inline constexpr double kMinWeightKg = 20, kMaxWeightKg = 300;
inline constexpr double kMinSegmentLengthM = 0.15, kMaxSegmentLengthM = 0.8;  ///< thigh, shank
inline constexpr double kMaxPerturbationN = 1000;                      ///< magnitude in (0, max]
inline constexpr double kMaxTriggerTimeS = 86400;                      ///< time trigger in [0, max]
inline constexpr double kMaxJointTriggerRad = 3.14159265358979323846;  ///< |angle| <= pi
inline constexpr double kUnitTolerance = 1e-6;           ///< | |direction| - 1 | <= tolerance
inline constexpr double kMaxDurationS = 4 * 3600.0;      ///< session duration in (0, max]
inline constexpr int kMaxGaitCycles = 10000;             ///< gait cycles in [1, max]
inline constexpr double kMaxWalkingSpeedMps = 2.0;       ///< [0, max]
inline constexpr double kMaxBodyWeightSupportPct = 100;  ///< [0, max]
inline constexpr double kMinFriction = 0.05, kMaxFriction = 3.0;
inline constexpr double kMaxForceLimitN = 1000;  ///< f_max, f_min, threshold in [0, max]
}  // namespace limits

/// The current year in UTC (the upper bound of birth_year).
int CurrentUtcYear();

/// Throws ValidationError for the first invalid field of `patient` (id and timestamps ignored):
/// code 1..32 characters without surrounding blanks, birth_year [1900, this year], height_m
/// [0.5, 2.5], weight_kg [20, 300], thigh/shank length [0.15, 0.8] m when set.
void ValidatePatient(const Patient& patient);

/// Throws ValidationError for a protocol without a name or JSON text, or for the first invalid
/// event (the field is named "events[i].<member>"): kind, trigger kind, trigger value range
/// (time [0, 86400] s, phase [0, 1), joint angle [-pi, pi] rad) and its optional upper end,
/// trigger cycle, joint name for joint_angle triggers only, segment(s), magnitude (0, 1000] N
/// and its optional upper end, unit direction, duration != 0.
void ValidateProtocol(const ProtocolRecord& protocol);

/// Throws ValidationError for invalid session parameters: controller non-empty, exactly one of
/// duration_s (0, 4 h] and gait_cycles [1, 10000], speed, support, friction and force limits in
/// range, f_min below both f_max.
void ValidateSessionParams(const SessionParams& params);

/// Throws ValidationError when `who` (the audit actor) is empty or blank.
void ValidateActor(std::string_view who);

}  // namespace exo
