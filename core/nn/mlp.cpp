#include "core/nn/mlp.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace exo {

std::string_view ActivationName(Activation activation) {
  switch (activation) {
    case Activation::kLinear:
      return "linear";
    case Activation::kTanh:
      return "tanh";
    case Activation::kRelu:
      return "relu";
  }
  return "invalid";
}

bool IsValidActivation(uint32_t value) { return value <= static_cast<uint32_t>(Activation::kRelu); }

Mlp::Mlp(int input_size, const std::vector<int>& sizes, const std::vector<Activation>& activations)
    : input_size_(input_size) {
  if (input_size <= 0 || sizes.empty() || sizes.size() != activations.size()) {
    throw std::invalid_argument("Mlp: need input_size > 0 (got " + std::to_string(input_size) +
                                ") and as many activations (" + std::to_string(activations.size()) +
                                ") as layer sizes (" + std::to_string(sizes.size()) +
                                "), at least one");
  }
  Eigen::Index offset = 0;
  int in = input_size;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    if (sizes[i] <= 0) {
      throw std::invalid_argument("Mlp: layer " + std::to_string(i) + " has size " +
                                  std::to_string(sizes[i]) + ", expected > 0");
    }
    Layer layer;
    layer.in = in;
    layer.out = sizes[i];
    layer.activation = activations[i];
    layer.weight_offset = offset;
    offset += static_cast<Eigen::Index>(layer.in) * layer.out;
    layer.bias_offset = offset;
    offset += layer.out;
    layers_.push_back(layer);
    in = layer.out;
  }
  params_ = Eigen::VectorXf::Zero(offset);
  grad_ = Eigen::VectorXf::Zero(offset);
}

void Mlp::InitializeOrthogonal(std::mt19937_64& rng, float hidden_gain, float output_gain) {
  std::normal_distribution<float> normal(0.0f, 1.0f);
  for (int i = 0; i < NumLayers(); ++i) {
    const Layer& l = layers_[static_cast<std::size_t>(i)];
    const int big = std::max(l.in, l.out);
    const int small = std::min(l.in, l.out);
    Eigen::MatrixXf a(big, small);
    for (Eigen::Index c = 0; c < a.cols(); ++c) {
      for (Eigen::Index r = 0; r < a.rows(); ++r) {
        a(r, c) = normal(rng);
      }
    }
    Eigen::HouseholderQR<Eigen::MatrixXf> qr(a);
    Eigen::MatrixXf q = qr.householderQ() * Eigen::MatrixXf::Identity(big, small);
    // fix the signs so that the distribution is uniform over orthogonal matrices
    for (int c = 0; c < small; ++c) {
      if (qr.matrixQR()(c, c) < 0) {
        q.col(c) *= -1.0f;
      }
    }
    const float gain = (i + 1 == NumLayers()) ? output_gain : hidden_gain;
    if (l.out >= l.in) {
      Weight(i) = gain * q;
    } else {
      Weight(i) = gain * q.transpose();
    }
    Bias(i).setZero();
  }
}

void Mlp::InitializeXavier(std::mt19937_64& rng) {
  for (int i = 0; i < NumLayers(); ++i) {
    const Layer& l = layers_[static_cast<std::size_t>(i)];
    const float limit = std::sqrt(6.0f / static_cast<float>(l.in + l.out));
    std::uniform_real_distribution<float> uniform(-limit, limit);
    auto w = Weight(i);
    for (Eigen::Index c = 0; c < w.cols(); ++c) {
      for (Eigen::Index r = 0; r < w.rows(); ++r) {
        w(r, c) = uniform(rng);
      }
    }
    Bias(i).setZero();
  }
}

Mlp Mlp::WithExtraInputs(int extra) const {
  if (extra < 0 || layers_.empty()) {
    throw std::invalid_argument("Mlp::WithExtraInputs: need a network and extra >= 0 (got " +
                                std::to_string(extra) + ")");
  }
  std::vector<int> sizes;
  std::vector<Activation> activations;
  for (const Layer& l : layers_) {
    sizes.push_back(l.out);
    activations.push_back(l.activation);
  }
  Mlp wider(input_size_ + extra, sizes, activations);  // parameters start at zero
  for (int i = 0; i < NumLayers(); ++i) {
    wider.Weight(i).leftCols(layer(i).in) = Weight(i);  // the first layer's new columns stay 0
    wider.Bias(i) = Bias(i);
  }
  return wider;
}

void Mlp::SetParameters(const Eigen::Ref<const Eigen::VectorXf>& parameters) {
  if (parameters.size() != params_.size()) {
    throw std::invalid_argument("Mlp::SetParameters: got " + std::to_string(parameters.size()) +
                                " values, the network has " + std::to_string(params_.size()));
  }
  params_ = parameters;
}

Eigen::Map<Eigen::MatrixXf> Mlp::Weight(int i) {
  const Layer& l = layers_[static_cast<std::size_t>(i)];
  return {params_.data() + l.weight_offset, l.out, l.in};
}
Eigen::Map<const Eigen::MatrixXf> Mlp::Weight(int i) const {
  const Layer& l = layers_[static_cast<std::size_t>(i)];
  return {params_.data() + l.weight_offset, l.out, l.in};
}
Eigen::Map<Eigen::VectorXf> Mlp::Bias(int i) {
  const Layer& l = layers_[static_cast<std::size_t>(i)];
  return {params_.data() + l.bias_offset, l.out};
}
Eigen::Map<const Eigen::VectorXf> Mlp::Bias(int i) const {
  const Layer& l = layers_[static_cast<std::size_t>(i)];
  return {params_.data() + l.bias_offset, l.out};
}

const Eigen::MatrixXf& Mlp::Forward(const Eigen::Ref<const Eigen::MatrixXf>& in_batch) {
  if (in_batch.rows() != input_size_ || layers_.empty()) {
    throw std::invalid_argument("Mlp::Forward: input has " + std::to_string(in_batch.rows()) +
                                " rows, the network expects " + std::to_string(input_size_));
  }
  outputs_.resize(layers_.size() + 1);
  outputs_[0] = in_batch;
  for (int i = 0; i < NumLayers(); ++i) {
    Eigen::MatrixXf& y = outputs_[static_cast<std::size_t>(i) + 1];
    y.resize(layers_[static_cast<std::size_t>(i)].out, in_batch.cols());
    y.noalias() = Weight(i) * outputs_[static_cast<std::size_t>(i)];
    y.colwise() += Bias(i);
    ApplyActivation(layers_[static_cast<std::size_t>(i)].activation, y);
  }
  return outputs_.back();
}

void Mlp::Backward(const Eigen::Ref<const Eigen::MatrixXf>& d_output, Eigen::MatrixXf* d_input) {
  if (outputs_.size() != layers_.size() + 1 || d_output.rows() != OutputSize() ||
      d_output.cols() != outputs_.back().cols()) {
    throw std::invalid_argument("Mlp::Backward: d_output is " + std::to_string(d_output.rows()) +
                                "x" + std::to_string(d_output.cols()) +
                                ", does not match the last Forward batch");
  }
  delta_ = d_output;
  for (int i = NumLayers() - 1; i >= 0; --i) {
    const Layer& l = layers_[static_cast<std::size_t>(i)];
    const Eigen::MatrixXf& in = outputs_[static_cast<std::size_t>(i)];
    MultiplyByActivationDerivative(l.activation, outputs_[static_cast<std::size_t>(i) + 1], delta_);
    Eigen::Map<Eigen::MatrixXf> grad_w(grad_.data() + l.weight_offset, l.out, l.in);
    Eigen::Map<Eigen::VectorXf> grad_b(grad_.data() + l.bias_offset, l.out);
    grad_w.noalias() += delta_ * in.transpose();
    grad_b += delta_.rowwise().sum();
    if (i > 0 || d_input != nullptr) {
      delta_prev_.resize(l.in, delta_.cols());
      delta_prev_.noalias() = Weight(i).transpose() * delta_;
      std::swap(delta_, delta_prev_);
    }
  }
  if (d_input != nullptr) {
    *d_input = delta_;
  }
}

const Eigen::MatrixXf& Mlp::ForwardTangent(const Eigen::Ref<const Eigen::VectorXf>& d_parameters) {
  if (outputs_.size() != layers_.size() + 1 || d_parameters.size() != params_.size()) {
    throw std::invalid_argument("Mlp::ForwardTangent: needs a Forward first and " +
                                std::to_string(params_.size()) + " values, got " +
                                std::to_string(d_parameters.size()));
  }
  tangents_.resize(layers_.size() + 1);
  for (int i = 0; i < NumLayers(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Layer& l = layers_[k];
    Eigen::Map<const Eigen::MatrixXf> d_w(d_parameters.data() + l.weight_offset, l.out, l.in);
    Eigen::Map<const Eigen::VectorXf> d_b(d_parameters.data() + l.bias_offset, l.out);
    Eigen::MatrixXf& t = tangents_[k + 1];
    t.resize(l.out, outputs_[k].cols());
    // d(W a + b) = dW a + W da + db; the network input is constant (da = 0 for layer 0)
    t.noalias() = d_w * outputs_[k];
    if (i > 0) {
      t.noalias() += Weight(i) * tangents_[k];
    }
    t.colwise() += d_b;
    MultiplyByActivationDerivative(l.activation, outputs_[k + 1], t);
  }
  return tangents_.back();
}

const Eigen::MatrixXf& Mlp::LastOutput() const {
  static const Eigen::MatrixXf kEmpty;
  return outputs_.empty() ? kEmpty : outputs_.back();
}

Mlp::Workspace Mlp::MakeWorkspace() const {
  Workspace workspace;
  for (const Layer& l : layers_) {
    workspace.activations.emplace_back(Eigen::VectorXf::Zero(l.out));
  }
  return workspace;
}

const Eigen::VectorXf& Mlp::ForwardOne(const Eigen::Ref<const Eigen::VectorXf>& input,
                                       Workspace& workspace) const {
  for (int i = 0; i < NumLayers(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    Eigen::VectorXf& y = workspace.activations[k];
    if (i == 0) {
      y.noalias() = Weight(i) * input;
    } else {
      y.noalias() = Weight(i) * workspace.activations[k - 1];
    }
    y += Bias(i);
    ApplyActivation(layers_[k].activation, y);
  }
  return workspace.activations.back();
}

}  // namespace exo
