#pragma once
// Running observation statistics and normalisation (what the policy sees is clip((x - mean) /
// std)).

#include <Eigen/Core>
#include <cstdint>

namespace exo {

/// Per-feature running mean and variance (Welford; Chan et al.'s parallel merge), and the
/// normalisation clip((x - mean) / sqrt(var + eps), ±clip). Statistics are kept in double.
/// Before any sample (count 0) the mean is 0 and the variance 1, so Normalize only clips.
///
/// Threads: const members from any number of threads while nobody mutates. Rollout workers each
/// keep their own instance and the trainer merges them in worker order, so the result does not
/// depend on scheduling.
class RunningNormalizer {
 public:
  /// Variance floor added before the square root.
  static constexpr double kEpsilon = 1e-8;

  RunningNormalizer() = default;
  /// `size` features, normalised values clipped to ±`clip` (> 0).
  explicit RunningNormalizer(int size, float clip = 10.0f);

  int size() const { return static_cast<int>(mean_.size()); }
  float clip() const { return clip_; }
  /// Number of samples seen (double, as it is merged and stored).
  double count() const { return count_; }
  const Eigen::VectorXd& mean() const { return mean_; }
  /// Sum of squared deviations from the mean (Welford's M2).
  const Eigen::VectorXd& sum_squared_deviations() const { return m2_; }
  /// Population variance per feature (1 before two samples).
  Eigen::VectorXd Variance() const;

  /// Adds one sample of size() values. Never allocates.
  void Update(const float* x);
  /// Adds every column of `batch` (size() x N).
  void Update(const Eigen::Ref<const Eigen::MatrixXf>& batch);
  /// Adds the statistics of `other` (same size) as if its samples had been Update()d here.
  /// Throws std::invalid_argument on a size mismatch.
  void Merge(const RunningNormalizer& other);
  /// Forgets all samples.
  void Reset();
  /// A copy with `extra` (>= 0) more features appended, each with mean 0 and variance 1 at the
  /// current count (then updated like the others). Allocates.
  RunningNormalizer WithExtraFeatures(int extra) const;
  /// Replaces the statistics (used by file loading). Throws std::invalid_argument on size
  /// mismatch, negative count or negative M2.
  void SetState(double count, const Eigen::VectorXd& mean, const Eigen::VectorXd& m2);

  /// Writes the normalised, clipped `in` (size() values) to `out` (size() values; may alias
  /// `in`). Never allocates; real-time safe.
  void Normalize(const float* in, float* out) const;
  /// Normalises every column of `batch` (size() x N).
  Eigen::MatrixXf Normalize(const Eigen::Ref<const Eigen::MatrixXf>& batch) const;

 private:
  double count_ = 0;
  Eigen::VectorXd mean_;
  Eigen::VectorXd m2_;
  float clip_ = 10.0f;
};

}  // namespace exo
