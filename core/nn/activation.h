#pragma once
// Element-wise activation functions of the MLP layers (Table 1: tanh hidden layers).

#include <Eigen/Core>
#include <cstdint>
#include <string_view>

namespace exo {

/// Activation applied after a layer's affine map. The numeric values are stored in model files:
/// never renumber them.
enum class Activation : uint8_t { kLinear = 0, kTanh = 1, kRelu = 2 };

/// Human-readable name ("linear", "tanh", "relu"); "invalid" for an out-of-range value.
std::string_view ActivationName(Activation activation);

/// True when `value` is the numeric value of an Activation (used when reading model files).
bool IsValidActivation(uint32_t value);

/// Applies `activation` in place to every coefficient of `x`. Never allocates.
template <typename Derived>
void ApplyActivation(Activation activation, Eigen::DenseBase<Derived>& x) {
  switch (activation) {
    case Activation::kLinear:
      break;
    case Activation::kTanh:
      // eigen's vectorised tanh: same value for the batch and the single-sample pass
      x.derived().array() = x.derived().array().tanh();
      break;
    case Activation::kRelu:
      x.derived().array() = x.derived().array().max(0.0f);
      break;
  }
}

/// Multiplies `grad` in place by the activation's derivative, written in terms of the layer's
/// output `y` = f(z): tanh' = 1 - y², relu' = [y > 0], linear' = 1. Never allocates.
template <typename DerivedY, typename DerivedG>
void MultiplyByActivationDerivative(Activation activation, const Eigen::DenseBase<DerivedY>& y,
                                    Eigen::DenseBase<DerivedG>& grad) {
  switch (activation) {
    case Activation::kLinear:
      break;
    case Activation::kTanh:
      grad.derived().array() *= 1.0f - y.derived().array().square();
      break;
    case Activation::kRelu:
      grad.derived().array() = (y.derived().array() > 0.0f).select(grad.derived().array(), 0.0f);
      break;
  }
}

}  // namespace exo
