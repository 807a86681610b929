#pragma once
// JSON of session results, shared by simulate and evaluate (keys are a contract: see README).

#include <nlohmann/json.hpp>

#include "app/wiring/simulated_session.h"

namespace exo::cli {

/// {"20": .., "40": .., ...} support-domain shares, %: under "zmp_support_pct" Table 11's (the
/// CoP of the sole pressure, core/geometry/sole_support.h), under "cart_table_zmp_support_pct"
/// the cart-table ZMP's.
nlohmann::json SupportJson(const std::array<double, 5>& pct);
/// {"right_hip": .., "left_hip": .., "right_knee": .., "left_knee": ..}.
nlohmann::json PerJointJson(const std::array<double, 4>& values);
/// The simulate command's object for one session.
nlohmann::json SessionJson(const app::SimulatedSessionResult& r, const std::string& controller);

}  // namespace exo::cli
