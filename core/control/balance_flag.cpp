#include "core/control/balance_flag.h"

#include <cmath>

namespace exo {

double CaptureDistance(double omega0, const CaptureConfig& config) {
  return config.step_reach_m * std::exp(-omega0 * config.step_time_s);
}

bool Capturable(const ConvexPolygon& support, double xcom_margin_m, double omega0,
                const CaptureConfig& config) {
  return support.size() > 0 && xcom_margin_m >= -CaptureDistance(omega0, config);
}

}  // namespace exo
