#include "core/nn/adam.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace exo {

Adam::Adam(Eigen::Index size, const Options& options)
    : options_(options), m_(Eigen::VectorXf::Zero(size)), v_(Eigen::VectorXf::Zero(size)) {
  if (!(options.learning_rate > 0) || !(options.beta1 >= 0 && options.beta1 < 1) ||
      !(options.beta2 >= 0 && options.beta2 < 1) || !(options.epsilon > 0)) {
    throw std::invalid_argument("Adam: learning rate " + std::to_string(options.learning_rate) +
                                ", beta1 " + std::to_string(options.beta1) + ", beta2 " +
                                std::to_string(options.beta2) +
                                "; expected lr > 0, betas in [0, 1), epsilon > 0");
  }
}

void Adam::Step(Eigen::Ref<Eigen::VectorXf> parameters,
                const Eigen::Ref<const Eigen::VectorXf>& gradient) {
  if (parameters.size() != m_.size() || gradient.size() != m_.size()) {
    throw std::invalid_argument("Adam::Step: parameters " + std::to_string(parameters.size()) +
                                ", gradient " + std::to_string(gradient.size()) +
                                ", optimiser size " + std::to_string(m_.size()));
  }
  ++t_;
  const float b1 = options_.beta1;
  const float b2 = options_.beta2;
  m_ = b1 * m_ + (1.0f - b1) * gradient;
  v_ = b2 * v_ + (1.0f - b2) * gradient.cwiseProduct(gradient);
  const double t = static_cast<double>(t_);
  const auto correction1 = static_cast<float>(1.0 - std::pow(static_cast<double>(b1), t));
  const auto correction2 = static_cast<float>(1.0 - std::pow(static_cast<double>(b2), t));
  const float step = options_.learning_rate / correction1;
  const float inv_sqrt_c2 = 1.0f / std::sqrt(correction2);
  parameters.array() -= step * m_.array() / ((v_.array().sqrt() * inv_sqrt_c2) + options_.epsilon);
}

void Adam::SetState(int64_t t, const Eigen::VectorXf& m, const Eigen::VectorXf& v) {
  if (t < 0 || m.size() != m_.size() || v.size() != v_.size()) {
    throw std::invalid_argument("Adam::SetState: t " + std::to_string(t) + ", moments " +
                                std::to_string(m.size()) + "/" + std::to_string(v.size()) +
                                ", expected t >= 0 and size " + std::to_string(m_.size()));
  }
  t_ = t;
  m_ = m;
  v_ = v;
}

}  // namespace exo
