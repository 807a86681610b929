#pragma once
// Multilayer perceptron in float (Eigen): the networks of the policy, the value function and the
// recognizer (paper Table 1, Tables 4-5).

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "core/nn/activation.h"

namespace exo {

/// A fully connected network y = f_L(W_L ... f_1(W_1 x + b_1) ... + b_L).
///
/// Batches are column-major: one column per sample (rows = features), so every sample is
/// contiguous in memory. All parameters live in one flat vector (what TRPO's conjugate gradient
/// works on), laid out layer by layer as W (out x in, column-major) followed by b (out).
///
/// Threads: the const members (parameters, ForwardOne) may be called from any number of threads
/// at once, each with its own Workspace, while nobody mutates the network. The batch members
/// (Forward, Backward, ForwardTangent) keep a cache inside the object: one thread at a time.
class Mlp {
 public:
  /// Shape of one layer and where its parameters sit in the flat vector.
  struct Layer {
    int in = 0;   ///< input width
    int out = 0;  ///< output width
    Activation activation = Activation::kLinear;
    Eigen::Index weight_offset = 0;  ///< index of W(0, 0) in the flat vector
    Eigen::Index bias_offset = 0;    ///< index of b(0) in the flat vector
  };

  /// Preallocated buffers for ForwardOne; one per calling thread. Made by MakeWorkspace().
  struct Workspace {
    std::vector<Eigen::VectorXf> activations;  ///< output of each layer
  };

  /// An empty network (no layers); only assignable.
  Mlp() = default;
  /// A network with `input_size` inputs and one layer per entry of `sizes` (its output width)
  /// and `activations` (its activation). Parameters start at zero: call an Initialize*.
  /// Throws std::invalid_argument on empty/mismatched lists or non-positive sizes.
  Mlp(int input_size, const std::vector<int>& sizes, const std::vector<Activation>& activations);

  /// Orthogonal initialisation (Saxe et al. 2014): each W is a random orthogonal matrix times
  /// `hidden_gain` (last layer: `output_gain`); biases zero. Deterministic for a given rng state.
  void InitializeOrthogonal(std::mt19937_64& rng, float hidden_gain, float output_gain);
  /// Xavier/Glorot uniform initialisation, U(±sqrt(6 / (in + out))); biases zero.
  void InitializeXavier(std::mt19937_64& rng);

  int InputSize() const { return input_size_; }
  /// A copy with `extra` (>= 0) more inputs appended, their first-layer weights zero: it
  /// computes the same function of the old inputs (observation-spec upgrades that append
  /// features keep a trained network). Allocates; not for the control tick.
  Mlp WithExtraInputs(int extra) const;
  /// Width of the last layer (0 for an empty network).
  int OutputSize() const { return layers_.empty() ? 0 : layers_.back().out; }
  int NumLayers() const { return static_cast<int>(layers_.size()); }
  const Layer& layer(int i) const { return layers_[static_cast<std::size_t>(i)]; }
  /// Number of scalar parameters (length of the flat vector).
  Eigen::Index NumParameters() const { return params_.size(); }

  /// The flat parameter vector.
  const Eigen::VectorXf& Parameters() const { return params_; }
  /// Replaces all parameters. Throws std::invalid_argument if the length differs.
  void SetParameters(const Eigen::Ref<const Eigen::VectorXf>& parameters);
  /// Views of layer i's weight (out x in) and bias (out) inside the flat vector.
  Eigen::Map<Eigen::MatrixXf> Weight(int i);
  Eigen::Map<const Eigen::MatrixXf> Weight(int i) const;
  Eigen::Map<Eigen::VectorXf> Bias(int i);
  Eigen::Map<const Eigen::VectorXf> Bias(int i) const;

  /// Batch forward pass; `in_batch` is InputSize() x N (one column per sample). Keeps every
  /// layer's output for Backward and ForwardTangent. Returns the OutputSize() x N output, valid
  /// until the next batch call. Allocates when N changes.
  const Eigen::MatrixXf& Forward(const Eigen::Ref<const Eigen::MatrixXf>& in_batch);
  /// Back-propagates dL/d(output) (OutputSize() x N, for the batch of the last Forward) and
  /// ADDS dL/d(parameters) to Gradient(). If `d_input` is given it receives dL/d(input).
  void Backward(const Eigen::Ref<const Eigen::MatrixXf>& d_output,
                Eigen::MatrixXf* d_input = nullptr);
  /// Forward-mode derivative: the change of the output of the last Forward batch along the
  /// parameter direction `d_parameters`, i.e. J v (OutputSize() x N). Valid until the next
  /// batch call.
  const Eigen::MatrixXf& ForwardTangent(const Eigen::Ref<const Eigen::VectorXf>& d_parameters);
  /// Output of the last Forward batch (empty before the first).
  const Eigen::MatrixXf& LastOutput() const;
  /// Accumulated parameter gradient, same layout as Parameters().
  const Eigen::VectorXf& Gradient() const { return grad_; }
  /// Sets Gradient() to zero.
  void ZeroGradient() { grad_.setZero(); }

  /// Buffers sized for ForwardOne (allocates; do it once, outside the real-time tick).
  Workspace MakeWorkspace() const;
  /// Single-sample forward pass into `workspace`; `input` has InputSize() entries. Never
  /// allocates and never throws when `workspace` came from MakeWorkspace() of a network of this
  /// shape (pass a VectorXf or a Map so that the Ref binds without a copy). Returns the output
  /// (a reference into `workspace`).
  const Eigen::VectorXf& ForwardOne(const Eigen::Ref<const Eigen::VectorXf>& input,
                                    Workspace& workspace) const;

 private:
  int input_size_ = 0;
  std::vector<Layer> layers_;
  Eigen::VectorXf params_;
  Eigen::VectorXf grad_;
  // batch cache: outputs_[0] is the input, outputs_[i + 1] the output of layer i
  std::vector<Eigen::MatrixXf> outputs_;
  std::vector<Eigen::MatrixXf> tangents_;
  Eigen::MatrixXf delta_, delta_prev_;
};

}  // namespace exo
