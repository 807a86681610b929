#pragma once
// Generalised advantage estimation (Schulman et al. 2016), with terminated and truncated
// episode ends told apart.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace exo {

/// How an environment step ended its episode, if it did.
enum class StepEnd : uint8_t {
  kNone = 0,        ///< the episode continues with the next step of the batch
  kTerminated = 1,  ///< terminal state (a fall): the future is worth 0
  kTruncated = 2,   ///< cut by a time limit or the end of the batch: bootstrap from V(s')
};

/// Advantages and value targets of a batch.
struct GaeResult {
  Eigen::VectorXd advantages;  ///< A_i
  Eigen::VectorXd returns;     ///< A_i + V(s_i): the value network's targets
};

/// δ_i = r_i + γ·v'_i − V(s_i), A_i = δ_i + γλ·A_{i+1} (A_{i+1} = 0 after an episode end), with
/// v'_i = 0 after kTerminated, bootstrap[i] = V(s_{i+1}) after kTruncated, and values[i + 1]
/// otherwise. `rewards`, `values`, `bootstrap`, `ends` have one entry per step; bootstrap is only
/// read at truncated steps. Throws std::invalid_argument on size mismatches or if the last step
/// does not end its episode.
GaeResult ComputeGae(const std::vector<double>& rewards, const Eigen::VectorXd& values,
                     const Eigen::VectorXd& bootstrap, const std::vector<StepEnd>& ends,
                     double gamma, double lambda);

}  // namespace exo
