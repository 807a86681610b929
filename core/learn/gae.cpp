#include "core/learn/gae.h"

#include <stdexcept>
#include <string>

namespace exo {

GaeResult ComputeGae(const std::vector<double>& rewards, const Eigen::VectorXd& values,
                     const Eigen::VectorXd& bootstrap, const std::vector<StepEnd>& ends,
                     double gamma, double lambda) {
  const auto n = static_cast<Eigen::Index>(rewards.size());
  if (values.size() != n || bootstrap.size() != n || static_cast<Eigen::Index>(ends.size()) != n) {
    throw std::invalid_argument("ComputeGae: " + std::to_string(n) + " rewards, " +
                                std::to_string(values.size()) + " values, " +
                                std::to_string(bootstrap.size()) + " bootstrap values, " +
                                std::to_string(ends.size()) + " ends; expected equal sizes");
  }
  if (n > 0 && ends.back() == StepEnd::kNone) {
    throw std::invalid_argument("ComputeGae: the last step must end its episode");
  }
  GaeResult result{Eigen::VectorXd(n), Eigen::VectorXd(n)};
  double next_advantage = 0;
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    const StepEnd end = ends[static_cast<std::size_t>(i)];
    double next_value = 0;
    if (end == StepEnd::kTruncated) {
      next_value = bootstrap[i];
    } else if (end == StepEnd::kNone) {
      next_value = values[i + 1];
    }
    const double delta = rewards[static_cast<std::size_t>(i)] + gamma * next_value - values[i];
    const double carry = end == StepEnd::kNone ? next_advantage : 0.0;
    result.advantages[i] = delta + gamma * lambda * carry;
    next_advantage = result.advantages[i];
  }
  result.returns = result.advantages + values;
  return result;
}

}  // namespace exo
