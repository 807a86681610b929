// Counts <-> joint units of one drive (core/hw/drive_config.h).

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/hw/drive_config.h"

namespace exo::hw {

double JointDriveConfig::CountsPerRad() const {
  return encoder_counts_per_rev * gear_ratio / (2.0 * std::numbers::pi);
}

int32_t JointDriveConfig::PositionToCounts(double q_rad) const {
  const double c = zero_offset_counts + sign * q_rad * CountsPerRad();
  constexpr double kMax = std::numeric_limits<int32_t>::max();
  constexpr double kMin = std::numeric_limits<int32_t>::min();
  return static_cast<int32_t>(std::llround(std::clamp(c, kMin, kMax)));
}

double JointDriveConfig::CountsToPosition(int32_t counts) const {
  return sign * (static_cast<double>(counts) - zero_offset_counts) / CountsPerRad();
}

int32_t JointDriveConfig::VelocityToCounts(double v) const {
  const double c = sign * v * CountsPerRad();
  constexpr double kMax = std::numeric_limits<int32_t>::max();
  return static_cast<int32_t>(std::llround(std::clamp(c, -kMax, kMax)));
}

double JointDriveConfig::CountsToVelocity(int32_t c) const {
  return sign * static_cast<double>(c) / CountsPerRad();
}

double JointDriveConfig::TorqueFromPerMille(int16_t per_mille) const {
  return sign * per_mille / 1000.0 * rated_torque_nm * gear_ratio;
}

std::array<int32_t, 2> JointDriveConfig::LimitCounts() const {
  const int32_t a = PositionToCounts(position_min_rad);
  const int32_t b = PositionToCounts(position_max_rad);
  return {std::min(a, b), std::max(a, b)};
}

}  // namespace exo::hw
