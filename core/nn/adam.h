#pragma once
// Adam (Kingma & Ba 2015) over a flat parameter vector: the value network's optimiser.

#include <Eigen/Core>
#include <cstdint>

namespace exo {

/// Adam with bias correction. Minimises: Step subtracts the update. One thread at a time.
class Adam {
 public:
  /// Hyper-parameters.
  struct Options {
    float learning_rate = 1e-3f;
    float beta1 = 0.9f;
    float beta2 = 0.999f;
    float epsilon = 1e-8f;
  };

  Adam() = default;
  /// An optimiser for `size` parameters, moments zero. Throws std::invalid_argument on a
  /// non-positive learning rate or betas outside [0, 1).
  Adam(Eigen::Index size, const Options& options);

  const Options& options() const { return options_; }
  Eigen::Index size() const { return m_.size(); }
  /// Number of steps taken (t in the paper).
  int64_t step_count() const { return t_; }
  const Eigen::VectorXf& first_moment() const { return m_; }
  const Eigen::VectorXf& second_moment() const { return v_; }

  /// One update of `parameters` with `gradient` (both size()). Throws std::invalid_argument on a
  /// size mismatch.
  void Step(Eigen::Ref<Eigen::VectorXf> parameters,
            const Eigen::Ref<const Eigen::VectorXf>& gradient);
  /// Restores a saved state (checkpoints). Throws std::invalid_argument on size mismatch or t < 0.
  void SetState(int64_t t, const Eigen::VectorXf& m, const Eigen::VectorXf& v);

 private:
  Options options_;
  Eigen::VectorXf m_;
  Eigen::VectorXf v_;
  int64_t t_ = 0;
};

}  // namespace exo
