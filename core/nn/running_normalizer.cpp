#include "core/nn/running_normalizer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace exo {

RunningNormalizer::RunningNormalizer(int size, float clip)
    : mean_(Eigen::VectorXd::Zero(size)), m2_(Eigen::VectorXd::Zero(size)), clip_(clip) {
  if (size < 0 || !(clip > 0.0f)) {
    throw std::invalid_argument("RunningNormalizer: size " + std::to_string(size) + ", clip " +
                                std::to_string(clip) + "; expected size >= 0 and clip > 0");
  }
}

Eigen::VectorXd RunningNormalizer::Variance() const {
  if (count_ < 2) {
    return Eigen::VectorXd::Ones(mean_.size());
  }
  return m2_ / count_;
}

void RunningNormalizer::Update(const float* x) {
  count_ += 1;
  for (Eigen::Index i = 0; i < mean_.size(); ++i) {
    const double delta = static_cast<double>(x[i]) - mean_[i];
    mean_[i] += delta / count_;
    m2_[i] += delta * (static_cast<double>(x[i]) - mean_[i]);
  }
}

void RunningNormalizer::Update(const Eigen::Ref<const Eigen::MatrixXf>& batch) {
  if (batch.rows() != mean_.size()) {
    throw std::invalid_argument("RunningNormalizer::Update: batch has " +
                                std::to_string(batch.rows()) + " rows, expected " +
                                std::to_string(mean_.size()));
  }
  for (Eigen::Index c = 0; c < batch.cols(); ++c) {
    Update(batch.col(c).data());
  }
}

void RunningNormalizer::Merge(const RunningNormalizer& other) {
  if (other.mean_.size() != mean_.size()) {
    throw std::invalid_argument("RunningNormalizer::Merge: sizes " + std::to_string(size()) +
                                " and " + std::to_string(other.size()) + " differ");
  }
  if (other.count_ == 0) {
    return;
  }
  const double total = count_ + other.count_;
  const Eigen::VectorXd delta = other.mean_ - mean_;
  m2_ += other.m2_ + delta.cwiseProduct(delta) * (count_ * other.count_ / total);
  mean_ += delta * (other.count_ / total);
  count_ = total;
}

void RunningNormalizer::Reset() {
  count_ = 0;
  mean_.setZero();
  m2_.setZero();
}

RunningNormalizer RunningNormalizer::WithExtraFeatures(int extra) const {
  if (extra < 0) {
    throw std::invalid_argument("RunningNormalizer::WithExtraFeatures: extra " +
                                std::to_string(extra) + " < 0");
  }
  RunningNormalizer wider(size() + extra, clip_);
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(wider.size());
  Eigen::VectorXd m2 = Eigen::VectorXd::Constant(wider.size(), count_);  // variance 1
  mean.head(size()) = mean_;
  m2.head(size()) = m2_;
  wider.SetState(count_, mean, m2);
  return wider;
}

void RunningNormalizer::SetState(double count, const Eigen::VectorXd& mean,
                                 const Eigen::VectorXd& m2) {
  if (mean.size() != mean_.size() || m2.size() != mean_.size() || !(count >= 0) ||
      (m2.array() < 0).any() || !mean.allFinite() || !m2.allFinite()) {
    throw std::invalid_argument(
        "RunningNormalizer::SetState: expected " + std::to_string(mean_.size()) +
        " finite means, M2 >= 0 and count >= 0 (got count " + std::to_string(count) + ")");
  }
  count_ = count;
  mean_ = mean;
  m2_ = m2;
}

void RunningNormalizer::Normalize(const float* in, float* out) const {
  const bool have_variance = count_ >= 2;
  for (Eigen::Index i = 0; i < mean_.size(); ++i) {
    const double var = have_variance ? m2_[i] / count_ : 1.0;
    const double z = (static_cast<double>(in[i]) - mean_[i]) / std::sqrt(var + kEpsilon);
    out[i] =
        static_cast<float>(std::clamp(z, -static_cast<double>(clip_), static_cast<double>(clip_)));
  }
}

Eigen::MatrixXf RunningNormalizer::Normalize(const Eigen::Ref<const Eigen::MatrixXf>& batch) const {
  if (batch.rows() != mean_.size()) {
    throw std::invalid_argument("RunningNormalizer::Normalize: batch has " +
                                std::to_string(batch.rows()) + " rows, expected " +
                                std::to_string(mean_.size()));
  }
  Eigen::MatrixXf out(batch.rows(), batch.cols());
  for (Eigen::Index c = 0; c < batch.cols(); ++c) {
    Normalize(batch.col(c).data(), out.col(c).data());
  }
  return out;
}

}  // namespace exo
