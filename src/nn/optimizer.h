// First-order optimisers over a flat parameter vector (Mlp::parameters())
// and its gradient (Mlp::gradients()), behind one runtime interface.
//
// Typical update (CleanRL / SB3 order):
//   net.Backward(grad_outputs);
//   ClipGradientNorm(net.gradients(), max_norm);   // optional
//   optimizer->Step(net.parameters(), net.gradients());
#ifndef QPOLE_NN_OPTIMIZER_H_
#define QPOLE_NN_OPTIMIZER_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/io.h"

namespace qpole {

// Scalar is float or double; both are instantiated in optimizer.cc.
template <typename Scalar>
class Optimizer {
 public:
  virtual ~Optimizer() = default;

  // Applies one update to `params` from `grads` and advances the step count,
  // with subnormal floats flushed to zero for the duration of the call (see
  // nn/flush_denormals.h). Does not allocate. REQUIRES: params.size() == grads.size() ==
  // num_parameters().
  virtual void Step(std::span<Scalar> params,
                    std::span<const Scalar> grads) = 0;

  // Number of parameters this optimiser was built for.
  virtual size_t num_parameters() const = 0;
  // Number of Step calls so far (restored by Load).
  virtual int64_t step_count() const = 0;
  // "adam" or "sgd".
  virtual std::string_view name() const = 0;

  // The learning rate the next Step uses: the config's until changed (a
  // learning-rate schedule sets it before each Step). Neither Save nor Load
  // touches it: Save stores the config's rate, and a resumed caller sets the
  // rate again from its own restored state. REQUIRES: rate >= 0.
  virtual void set_learning_rate(double rate) = 0;
  virtual double learning_rate() const = 0;

  // Writes the complete state (kind, hyperparameters, step count, moment
  // buffers) so that Load + Step reproduces an uninterrupted run bit for bit.
  virtual void Save(BinaryWriter& out) const = 0;
  // Replaces this optimiser's state with what Save wrote. Throws Error if the
  // data is truncated, of another optimiser kind or scalar type, or was
  // saved for a different number of parameters; hyperparameters stored in
  // the data must equal this optimiser's (a config change between save and
  // resume is an error, not a silent override).
  virtual void Load(BinaryReader& in) = 0;
};

// Where Adam adds epsilon.
enum class AdamEpsilonMode {
  // Keras / TensorFlow (tf.raw_ops.ApplyAdam; Kingma & Ba 2015, end of
  // Sec. 2, "epsilon hat"):
  //   lr_t = lr * sqrt(1 - beta2^t) / (1 - beta1^t)
  //   theta -= lr_t * m / (sqrt(v) + epsilon)
  kKeras,
  // PyTorch (torch.optim.Adam; Algorithm 1 of Kingma & Ba):
  //   theta -= (lr / (1 - beta1^t)) * m / (sqrt(v) / sqrt(1 - beta2^t) + eps)
  kPyTorch,
};

// Defaults are Keras' (tf.keras.optimizers.Adam), the report's optimiser.
struct AdamConfig {
  double learning_rate = 0.001;  // lr, > 0
  double beta1 = 0.9;            // first-moment decay, in [0, 1)
  double beta2 = 0.999;          // second-moment decay, in [0, 1)
  double epsilon = 1e-7;         // > 0; Keras 1e-7, PyTorch 1e-8
  AdamEpsilonMode epsilon_mode = AdamEpsilonMode::kKeras;

  // Throws Error naming the first bad field ("adam.beta1 = 1: must be in
  // [0, 1)").
  void Validate() const;
};

// Adam (Kingma & Ba 2015). At step t (1-based), for every parameter:
//   m = m + (g - m) * (1 - beta1)        (Keras' form of beta1 m + (1-beta1) g)
//   v = v + (g*g - v) * (1 - beta2)
// then the update of `epsilon_mode`. m and v are Scalar; the bias
// corrections beta^t are computed in double (binary exponentiation: only
// multiplications, the same bits on every CPU, unlike std::pow) and the resulting
// step sizes rounded to Scalar once per step.
template <typename Scalar>
class Adam final : public Optimizer<Scalar> {
 public:
  // Throws Error if config.Validate() does. Moments start at zero.
  Adam(size_t num_parameters, const AdamConfig& config);

  void Step(std::span<Scalar> params, std::span<const Scalar> grads) override;
  size_t num_parameters() const override { return m_.size(); }
  int64_t step_count() const override { return t_; }
  std::string_view name() const override { return "adam"; }
  void set_learning_rate(double rate) override;
  double learning_rate() const override { return learning_rate_; }
  void Save(BinaryWriter& out) const override;
  void Load(BinaryReader& in) override;

  const AdamConfig& config() const { return config_; }
  // Moment estimates, for tests and diagnostics.
  std::span<const Scalar> first_moment() const { return m_; }
  std::span<const Scalar> second_moment() const { return v_; }

 private:
  AdamConfig config_;
  double learning_rate_;  // starts as config_.learning_rate
  int64_t t_ = 0;
  std::vector<Scalar> m_;
  std::vector<Scalar> v_;
};

struct SgdConfig {
  double learning_rate = 0.01;  // > 0 (Keras' SGD default)
  double momentum = 0.0;        // in [0, 1); 0 = plain SGD

  // Throws Error naming the first bad field.
  void Validate() const;
};

// Stochastic gradient descent, PyTorch's momentum form:
//   momentum == 0:  theta -= lr * g
//   otherwise:      buf = g (first step), buf = momentum * buf + g (later);
//                   theta -= lr * buf
template <typename Scalar>
class Sgd final : public Optimizer<Scalar> {
 public:
  // Throws Error if config.Validate() does.
  Sgd(size_t num_parameters, const SgdConfig& config);

  void Step(std::span<Scalar> params, std::span<const Scalar> grads) override;
  size_t num_parameters() const override { return n_; }
  int64_t step_count() const override { return t_; }
  std::string_view name() const override { return "sgd"; }
  void set_learning_rate(double rate) override;
  double learning_rate() const override { return learning_rate_; }
  void Save(BinaryWriter& out) const override;
  void Load(BinaryReader& in) override;

  const SgdConfig& config() const { return config_; }

 private:
  SgdConfig config_;
  double learning_rate_;  // starts as config_.learning_rate
  size_t n_;
  int64_t t_ = 0;
  std::vector<Scalar> buf_;  // momentum buffer (empty when momentum == 0)
};

// Global gradient-norm clipping, as torch.nn.utils.clip_grad_norm_: computes
// the L2 norm of all of `grads` (in double, in a fixed summation order that
// does not depend on the CPU, see optimizer.cc), c = max_norm / (norm + 1e-6),
// and if c < 1 multiplies every gradient by c (rounded to Scalar). Returns
// the norm before clipping. max_norm <= 0 or +infinity disables clipping (the norm is
// still returned). REQUIRES: max_norm is not NaN.
template <typename Scalar>
double ClipGradientNorm(std::span<Scalar> grads, double max_norm);

}  // namespace qpole

#endif  // QPOLE_NN_OPTIMIZER_H_
