#pragma once
// The TRPO policy step's batch passes spread over threads: each thread holds a copy of the
// policy and works on one contiguous share of the batch's columns.

#include <Eigen/Core>
#include <vector>

#include "core/nn/gaussian_policy.h"

namespace exo {

/// Copies of one GaussianPolicy that evaluate a batch in `threads` contiguous column shares at
/// once (share 0 on the calling thread, the others on std::threads joined before each call
/// returns). The results are those of the whole batch: means side by side, gradients summed,
/// Fisher-vector products weighted by share size. With one thread it computes exactly what
/// GaussianPolicy does. Shares are fixed by the column count, so results depend on `threads`
/// but not on scheduling. One calling thread; allocates (not for the control tick).
class SplitPolicy {
 public:
  /// Copies `policy` `threads` times (>= 1).
  SplitPolicy(const GaussianPolicy& policy, int threads);

  /// Sets the flat parameters of every copy (GaussianPolicy::SetParameters).
  void SetParameters(const Eigen::VectorXf& parameters);
  /// The log-std of the copies.
  const Eigen::VectorXf& log_std() const { return parts_.front().log_std(); }
  /// Means of every column (ActionSize() x N); caches the batch, split, for the members below.
  const Eigen::MatrixXf& ForwardMean(const Eigen::MatrixXf& observations);
  /// GaussianPolicy::LogProbGradient over the batch of the last ForwardMean: the sum of the
  /// shares' gradients.
  Eigen::VectorXf LogProbGradient(const Eigen::MatrixXf& actions, const Eigen::VectorXd& weights);
  /// GaussianPolicy::FisherVectorProduct over the batch of the last ForwardMean: the shares'
  /// products weighted by their column counts.
  Eigen::VectorXf FisherVectorProduct(const Eigen::VectorXf& v);

 private:
  // runs task(k) for every share k with columns, share 0 on this thread
  template <typename Task>
  void ForEachShare(const Task& task);

  std::vector<GaussianPolicy> parts_;
  std::vector<Eigen::Index> begin_, count_;  // the shares of the last ForwardMean
  Eigen::MatrixXf means_;
};

}  // namespace exo
