// A fully connected network with ReLU hidden layers and a linear output: the
// Q-network of the report's DQN and Double DQN (Sec. V-B: Dense 24, Dense 24,
// Dense n_actions; Keras' Sequential of Dense layers).
//
// Layout. A batch is a column-major Eigen matrix with ONE SAMPLE PER COLUMN:
// inputs are (input_size x batch), outputs (output_size x batch). With the
// batch as columns every layer is one GEMM  Z = W * A + b  with W stored
// column-major (fan_out x fan_in), which is Eigen's fastest form.
//
// Parameters. All weights and biases live in ONE contiguous vector, layer by
// layer: W_1 (column-major, fan_out x fan_in), b_1, W_2, b_2, ... The
// gradient vector has exactly the same layout, so an optimiser walks two flat
// spans. Weights(l) and Biases(l) are views into that vector.
//
// Copies. An MLP is a plain value: copying it copies parameters, gradients
// and scratch, and the copy is fully independent (target networks).
//
// Subnormals. Forward, Backward and Predict run with subnormal floats
// flushed to zero (see nn/flush_denormals.h; TensorFlow does the same), and
// restore the caller's floating-point mode on return.
//
// Threads. Const methods (Predict, PredictOne, GreedyAction) write into
// per-object scratch buffers, so one MLP object must not be used from two
// threads at once, even through const methods. Distinct objects are
// independent.
#ifndef QPOLE_NN_MLP_H_
#define QPOLE_NN_MLP_H_

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/io.h"
#include "core/random.h"

namespace qpole {

// How initial weights and biases are drawn. fan_in / fan_out are a layer's
// input and output sizes.
enum class InitScheme {
  // Keras Dense default: W ~ U(-limit, limit), limit = sqrt(6/(fan_in +
  // fan_out)) (Glorot & Bengio 2010, eq. 16); biases zero.
  kGlorotUniform,
  // Keras he_uniform: W ~ U(-limit, limit), limit = sqrt(6/fan_in) (He et al.
  // 2015); biases zero.
  kHeUniform,
  // torch.nn.Linear.reset_parameters: W and b ~ U(-k, k), k = 1/sqrt(fan_in)
  // (kaiming_uniform_ with a = sqrt(5)).
  kTorchDefault,
};

// Returns "glorot_uniform", "he_uniform" or "torch_default".
std::string_view InitSchemeName(InitScheme scheme);
// Inverse of InitSchemeName. Throws Error naming the value and the allowed
// names otherwise.
InitScheme ParseInitScheme(std::string_view name);

// How Backward treats the gradient vector.
enum class GradientMode {
  kOverwrite,   // gradients = dLoss/dtheta of this batch
  kAccumulate,  // gradients += dLoss/dtheta of this batch
};

// Scalar is float (training) or double (gradient checks); both are
// instantiated in mlp.cc.
template <typename Scalar>
class Mlp {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixMap = Eigen::Map<Matrix>;
  using ConstMatrixMap = Eigen::Map<const Matrix>;
  using VectorMap = Eigen::Map<Vector>;
  using ConstVectorMap = Eigen::Map<const Vector>;
  using ConstMatrixRef = Eigen::Ref<const Matrix>;

  // Builds a network with the given layer sizes, input first, output last
  // (e.g. {4, 24, 24, 2}: two hidden layers of 24), and initialises it.
  //
  // Draw order (all from `rng`, each value static_cast<Scalar> of
  // rng.Uniform(-limit, limit) in double): layer 1 first; within a layer the
  // weights in storage order (column-major: all outputs for input 0, then for
  // input 1, ...), then, for kTorchDefault only, the biases in order.
  // Schemes with zero biases draw nothing for them. Gradients start at zero.
  //
  // Throws Error if there are fewer than 2 sizes or a size is outside
  // [1, 65536].
  Mlp(std::vector<int> layer_sizes, InitScheme init, Pcg64& rng);

  // Sizes as given at construction (input, hidden..., output).
  const std::vector<int>& layer_sizes() const { return sizes_; }
  // Number of dense layers (layer_sizes().size() - 1).
  int num_layers() const { return static_cast<int>(sizes_.size()) - 1; }
  int input_size() const { return sizes_.front(); }
  int output_size() const { return sizes_.back(); }
  // Number of weights and biases in all layers.
  size_t num_parameters() const { return params_.size(); }

  // All parameters / gradients, in the layout described at the top.
  std::span<Scalar> parameters() { return params_; }
  std::span<const Scalar> parameters() const { return params_; }
  std::span<Scalar> gradients() { return grads_; }
  std::span<const Scalar> gradients() const { return grads_; }
  // Sets every gradient to zero.
  void ZeroGradients();

  // Views of layer l's weights (fan_out x fan_in) and biases (fan_out), and
  // of their gradients. REQUIRES: 0 <= l < num_layers().
  MatrixMap Weights(int l);
  ConstMatrixMap Weights(int l) const;
  VectorMap Biases(int l);
  ConstVectorMap Biases(int l) const;
  ConstMatrixMap WeightGradients(int l) const;
  ConstVectorMap BiasGradients(int l) const;

  // Forward pass for a batch, caching every layer's activations for
  // Backward. Returns the outputs (output_size x batch), valid until the next
  // Forward. Allocates only when the batch size differs from the previous
  // Forward's. REQUIRES: inputs.rows() == input_size(), inputs.cols() >= 1.
  const Matrix& Forward(const ConstMatrixRef& inputs);

  // Backpropagates dLoss/dOutputs (output_size x batch, the batch of the last
  // Forward) and writes or adds (see GradientMode) the gradient of the loss
  // with respect to every weight and bias. Does not allocate.
  // REQUIRES: Forward was called; grad_outputs has the shape of its result.
  void Backward(const ConstMatrixRef& grad_outputs,
                GradientMode mode = GradientMode::kOverwrite);

  // Forward pass without caching (target networks, Double DQN's argmax on
  // next states). Writes outputs (output_size x batch) to *outputs, resizing
  // it if needed. Does not disturb the cache of the last Forward, so it may
  // run between Forward and Backward. Allocates only when the batch size
  // differs from the previous Predict's (and when *outputs must be resized).
  // REQUIRES: inputs.rows() == input_size(), inputs.cols() >= 1.
  void Predict(const ConstMatrixRef& inputs, Matrix* outputs) const;

  // Single-state forward pass into buffers held by the object: never
  // allocates. Returns the output_size() outputs, valid until the next
  // PredictOne/GreedyAction on this object. Computes the same values as
  // Predict on a one-column batch up to rounding (summation order may
  // differ). REQUIRES: state.size() == input_size().
  std::span<const Scalar> PredictOne(std::span<const Scalar> state) const;

  // argmax of PredictOne(state); ties go to the lowest index (numpy.argmax).
  // A NaN output is never chosen over a number. REQUIRES: as PredictOne.
  int GreedyAction(std::span<const Scalar> state) const;

  // Polyak update of this (target) network towards `online`:
  //   theta = (1 - tau) * theta + tau * theta_online
  // in that order (SB3's polyak_update). tau = 1 copies the parameters.
  // Gradients are untouched. REQUIRES: same layer_sizes(); 0 <= tau <= 1.
  void SoftUpdateFrom(const Mlp& online, Scalar tau);

  // Copies the parameters of `other` (hard target update) without touching
  // gradients or reallocating. REQUIRES: same layer_sizes().
  void CopyParametersFrom(const Mlp& other);

  // Writes the architecture and parameters (not gradients or scratch):
  // tag "qpole.Mlp", format version, sizeof(Scalar), layer sizes, parameters.
  void Save(BinaryWriter& out) const;
  // Reads what Save wrote. The result has zero gradients and equals the
  // saved network bit for bit. Throws Error if the data is truncated, of
  // another kind, version or scalar type, has impossible sizes, a parameter
  // count that does not match the sizes, or a non-finite parameter; and,
  // where `inputs` / `outputs` are positive, when the first / last layer
  // size differs from them. Nothing is allocated beyond what the data holds.
  static Mlp Load(BinaryReader& in, int inputs = 0, int outputs = 0);

  // A table like Keras' model.summary() for the equivalent Sequential of
  // Dense layers (TF 2.x layout, line length 65): layer names dense,
  // dense_1, ..., output shapes "(None, n)", parameter counts, and the
  // totals. For {4, 24, 24, 2} the counts are 120, 600, 50, total 770.
  std::string KerasSummary(std::string_view model_name = "sequential") const;

 private:
  explicit Mlp(std::vector<int> layer_sizes);  // zero parameters

  // Offsets of layer l's weights and biases in params_ / grads_.
  size_t WeightOffset(int l) const { return offsets_[l]; }
  size_t BiasOffset(int l) const {
    return offsets_[l] + static_cast<size_t>(sizes_[l]) * sizes_[l + 1];
  }
  // Backward on the float kernel (nn/dense_kernel.h).
  void BackwardKernel(const ConstMatrixRef& grad_outputs, bool add);
  // Resizes the per-layer matrices of `cache` to `batch` columns.
  void ResizeBatch(std::vector<Matrix>& cache, Eigen::Index batch) const;

  std::vector<int> sizes_;
  std::vector<size_t> offsets_;  // start of W_l in params_, per layer
  std::vector<Scalar> params_;
  std::vector<Scalar> grads_;

  // Forward cache: activations_[0] = inputs, activations_[l] = output of
  // layer l (after ReLU for hidden layers, linear for the last).
  std::vector<Matrix> activations_;
  // Backward scratch: deltas_[l] = dLoss/dZ of dense layer l (0-based) for
  // l < num_layers() - 1; the last layer's is the caller's grad_outputs.
  std::vector<Matrix> deltas_;
  // Predict scratch: hidden activations only.
  mutable std::vector<Matrix> predict_scratch_;
  // PredictOne scratch: two ping-pong buffers of the widest layer.
  mutable Vector single_a_;
  mutable Vector single_b_;
  // Float-kernel scratch (transposed weights, a weight gradient before it is
  // transposed into place, a bias-gradient sum); used within one call only.
  mutable std::vector<Scalar> kernel_scratch_;
};

extern template class Mlp<float>;
extern template class Mlp<double>;

}  // namespace qpole

#endif  // QPOLE_NN_MLP_H_
