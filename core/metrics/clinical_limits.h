#pragma once
// The interaction-force limits of the paper, written once for every layer: the simulation's
// strap model, the rewards, the recognizer, the safety supervisor, the CAN cuffs, the session
// parameters, the reports and the screens (paper §2.2, §5.2, §6; docs/architecture.md).

namespace exo {

/// f_max of r_s at the thigh (hip joint) and the shank (knee joint), N (§2.2, §5.2).
inline constexpr double kFMaxHipN = 300;
inline constexpr double kFMaxKneeN = 65;
/// f_min: below it the wearer is satisfied (r_s = 1), N (§2.2).
inline constexpr double kFMinN = 10;
/// The safety threshold: the supervisor warns above it, the recognizer flags at it, N (§6,
/// Experiment 2: where the corrector takes over).
inline constexpr double kForceSafetyThresholdN = 180;

}  // namespace exo
