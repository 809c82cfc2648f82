#include "nn/mlp.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <type_traits>
#include <utility>

#include "core/error.h"
#include "nn/dense_kernel.h"
#include "nn/flush_denormals.h"

namespace qpole {
namespace {

constexpr int kMaxLayerSize = 65536;
constexpr int kMaxLayers = 1024;
constexpr char kTag[] = "qpole.Mlp";
constexpr uint32_t kFormatVersion = 1;

void ValidateSizes(const std::vector<int>& sizes) {
  if (sizes.size() < 2) {
    throw Error("network layer_sizes: need at least an input and an output "
                "size, got " + std::to_string(sizes.size()) + " size(s)");
  }
  for (size_t i = 0; i < sizes.size(); ++i) {
    if (sizes[i] < 1 || sizes[i] > kMaxLayerSize) {
      throw Error("network layer_sizes[" + std::to_string(i) + "] = " +
                  std::to_string(sizes[i]) + ": must be in [1, " +
                  std::to_string(kMaxLayerSize) + "]");
    }
  }
}

// *out = W * a + b (broadcast over columns), then max(., 0) if relu.
// Resizes *out only when its shape differs.
template <typename Scalar, typename W, typename B, typename A>
void DenseForward(const W& w, const B& b, const A& a, bool relu,
    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>* out) {
  const Eigen::Index batch = a.cols();
  if (out->rows() != w.rows() || out->cols() != batch) {
    out->resize(w.rows(), batch);
  }
  // Starting from the bias and accumulating spares Eigen's GEMM its zero
  // fill and a separate bias pass.
  for (Eigen::Index j = 0; j < batch; ++j) out->col(j) = b;
  out->noalias() += w * a;
  if (relu) {
    Scalar* z = out->data();
    const Eigen::Index size = out->size();
    for (Eigen::Index i = 0; i < size; ++i) z[i] = std::max(z[i], Scalar(0));
  }
}

// Float networks run on the kernel of nn/dense_kernel.h (the same bits on
// every CPU, see nn/kernel.h); double networks (the gradient checks'
// reference, never an output) on Eigen.
template <typename Scalar>
constexpr bool kUseKernel = std::is_same_v<Scalar, float>;

// out (fan_out x batch, leading dimension fan_out) = W * in + b, then ReLU
// if relu; in(k, j) = in[k + j * ld_in].
void KernelDense(const float* w, const float* b, int fan_out, int fan_in,
                 const float* in, std::ptrdiff_t ld_in, int batch, bool relu,
                 float* out) {
  internal::GemmArgs g;
  g.m = fan_out;
  g.n = batch;
  g.p = fan_in;
  g.l = w;
  g.ldl = fan_out;
  g.r = in;
  g.rk = 1;
  g.rn = ld_in;
  g.c = out;
  g.ldc = fan_out;
  g.bias = b;
  g.epilogue = relu ? internal::Epilogue::kRelu : internal::Epilogue::kNone;
  internal::Gemm(g);
}


}  // namespace

std::string_view InitSchemeName(InitScheme scheme) {
  switch (scheme) {
    case InitScheme::kGlorotUniform: return "glorot_uniform";
    case InitScheme::kHeUniform: return "he_uniform";
    case InitScheme::kTorchDefault: return "torch_default";
  }
  return "?";
}

InitScheme ParseInitScheme(std::string_view name) {
  for (InitScheme s : {InitScheme::kGlorotUniform, InitScheme::kHeUniform,
                       InitScheme::kTorchDefault}) {
    if (name == InitSchemeName(s)) return s;
  }
  throw Error("network init '" + std::string(name) +
              "': must be one of glorot_uniform, he_uniform, torch_default");
}

template <typename Scalar>
Mlp<Scalar>::Mlp(std::vector<int> layer_sizes) : sizes_(std::move(layer_sizes)) {
  ValidateSizes(sizes_);
  size_t total = 0;
  int widest = 0;
  for (int l = 0; l < num_layers(); ++l) {
    offsets_.push_back(total);
    total += static_cast<size_t>(sizes_[l]) * sizes_[l + 1] + sizes_[l + 1];
  }
  for (int s : sizes_) widest = std::max(widest, s);
  params_.assign(total, Scalar(0));
  grads_.assign(total, Scalar(0));
  activations_.resize(sizes_.size());
  deltas_.resize(std::max(0, num_layers() - 1));
  predict_scratch_.resize(std::max(0, num_layers() - 1));
  single_a_ = Vector::Zero(widest);
  single_b_ = Vector::Zero(widest);
  size_t largest_layer = 0;
  for (int l = 0; l < num_layers(); ++l) {
    largest_layer = std::max(largest_layer,
                             static_cast<size_t>(sizes_[l]) * sizes_[l + 1]);
  }
  if constexpr (kUseKernel<Scalar>) {
    kernel_scratch_.assign(largest_layer + widest, Scalar(0));
  }
}

template <typename Scalar>
Mlp<Scalar>::Mlp(std::vector<int> layer_sizes, InitScheme init, Pcg64& rng)
    : Mlp(std::move(layer_sizes)) {
  for (int l = 0; l < num_layers(); ++l) {
    const double fan_in = sizes_[l];
    const double fan_out = sizes_[l + 1];
    double limit = 0.0;
    bool draw_biases = false;
    switch (init) {
      case InitScheme::kGlorotUniform:
        limit = std::sqrt(6.0 / (fan_in + fan_out));
        break;
      case InitScheme::kHeUniform:
        limit = std::sqrt(6.0 / fan_in);
        break;
      case InitScheme::kTorchDefault:
        limit = 1.0 / std::sqrt(fan_in);
        draw_biases = true;
        break;
    }
    Scalar* w = params_.data() + WeightOffset(l);
    const size_t n_weights = static_cast<size_t>(sizes_[l]) * sizes_[l + 1];
    for (size_t i = 0; i < n_weights; ++i) {
      w[i] = static_cast<Scalar>(rng.Uniform(-limit, limit));
    }
    if (draw_biases) {
      Scalar* b = params_.data() + BiasOffset(l);
      for (int i = 0; i < sizes_[l + 1]; ++i) {
        b[i] = static_cast<Scalar>(rng.Uniform(-limit, limit));
      }
    }
  }
}

template <typename Scalar>
void Mlp<Scalar>::ZeroGradients() {
  std::fill(grads_.begin(), grads_.end(), Scalar(0));
}

template <typename Scalar>
typename Mlp<Scalar>::MatrixMap Mlp<Scalar>::Weights(int l) {
  QPOLE_CHECK(l >= 0 && l < num_layers());
  return MatrixMap(params_.data() + WeightOffset(l), sizes_[l + 1], sizes_[l]);
}

template <typename Scalar>
typename Mlp<Scalar>::ConstMatrixMap Mlp<Scalar>::Weights(int l) const {
  QPOLE_CHECK(l >= 0 && l < num_layers());
  return ConstMatrixMap(params_.data() + WeightOffset(l), sizes_[l + 1],
                        sizes_[l]);
}

template <typename Scalar>
typename Mlp<Scalar>::VectorMap Mlp<Scalar>::Biases(int l) {
  QPOLE_CHECK(l >= 0 && l < num_layers());
  return VectorMap(params_.data() + BiasOffset(l), sizes_[l + 1]);
}

template <typename Scalar>
typename Mlp<Scalar>::ConstVectorMap Mlp<Scalar>::Biases(int l) const {
  QPOLE_CHECK(l >= 0 && l < num_layers());
  return ConstVectorMap(params_.data() + BiasOffset(l), sizes_[l + 1]);
}

template <typename Scalar>
typename Mlp<Scalar>::ConstMatrixMap Mlp<Scalar>::WeightGradients(int l) const {
  QPOLE_CHECK(l >= 0 && l < num_layers());
  return ConstMatrixMap(grads_.data() + WeightOffset(l), sizes_[l + 1],
                        sizes_[l]);
}

template <typename Scalar>
typename Mlp<Scalar>::ConstVectorMap Mlp<Scalar>::BiasGradients(int l) const {
  QPOLE_CHECK(l >= 0 && l < num_layers());
  return ConstVectorMap(grads_.data() + BiasOffset(l), sizes_[l + 1]);
}

template <typename Scalar>
void Mlp<Scalar>::ResizeBatch(std::vector<Matrix>& cache,
                              Eigen::Index batch) const {
  // cache[i] holds the output of dense layer i+1 (hidden layers only for the
  // Predict / delta scratch).
  for (size_t i = 0; i < cache.size(); ++i) {
    if (cache[i].cols() != batch) cache[i].resize(sizes_[i + 1], batch);
  }
}

template <typename Scalar>
const typename Mlp<Scalar>::Matrix& Mlp<Scalar>::Forward(
    const ConstMatrixRef& inputs) {
  QPOLE_CHECK_EQ(inputs.rows(), static_cast<Eigen::Index>(input_size()));
  QPOLE_CHECK_GE(inputs.cols(), 1);
  internal::ScopedFlushDenormals flush;
  const Eigen::Index batch = inputs.cols();
  if (activations_[0].cols() != batch) {
    for (size_t i = 0; i < activations_.size(); ++i) {
      activations_[i].resize(sizes_[i], batch);
    }
    ResizeBatch(deltas_, batch);
  }
  activations_[0] = inputs;
  const int n = num_layers();
  if constexpr (kUseKernel<Scalar>) {
    for (int l = 0; l < n; ++l) {
      KernelDense(params_.data() + WeightOffset(l),
                  params_.data() + BiasOffset(l), sizes_[l + 1], sizes_[l],
                  activations_[l].data(), sizes_[l], static_cast<int>(batch),
                  l + 1 < n, activations_[l + 1].data());
    }
    return activations_[n];
  }
  for (int l = 0; l < n; ++l) {
    DenseForward<Scalar>(Weights(l), Biases(l), activations_[l], l + 1 < n,
                         &activations_[l + 1]);
  }
  return activations_[n];
}

template <typename Scalar>
void Mlp<Scalar>::Backward(const ConstMatrixRef& grad_outputs,
                           GradientMode mode) {
  const int n = num_layers();
  const Eigen::Index batch = activations_[0].cols();
  QPOLE_CHECK_GE(batch, 1);  // Forward was called
  QPOLE_CHECK_EQ(grad_outputs.rows(), static_cast<Eigen::Index>(output_size()));
  QPOLE_CHECK_EQ(grad_outputs.cols(), batch);
  const bool add = mode == GradientMode::kAccumulate;
  internal::ScopedFlushDenormals flush;
  if constexpr (kUseKernel<Scalar>) {
    BackwardKernel(grad_outputs, add);
    return;
  }
  for (int l = n - 1; l >= 0; --l) {
    // delta = dLoss/dZ of layer l (0-based dense layer index).
    const ConstMatrixRef delta =
        (l == n - 1) ? grad_outputs : ConstMatrixRef(deltas_[l]);
    MatrixMap dw(grads_.data() + WeightOffset(l), sizes_[l + 1], sizes_[l]);
    VectorMap db(grads_.data() + BiasOffset(l), sizes_[l + 1]);
    const Matrix& a_prev = activations_[l];
    if (add) {
      dw.noalias() += delta * a_prev.transpose();
    } else {
      dw.noalias() = delta * a_prev.transpose();
      db.setZero();
    }
    // db += sum over the batch of delta's columns (contiguous, vectorised).
    for (Eigen::Index j = 0; j < batch; ++j) db += delta.col(j);
    if (l > 0) {
      Matrix& delta_prev = deltas_[l - 1];
      delta_prev.noalias() = Weights(l).transpose() * delta;
      // ReLU'(z) = [z > 0] = [a > 0] for a = max(z, 0).
      Scalar* d = delta_prev.data();
      const Scalar* a = a_prev.data();
      const Eigen::Index size = delta_prev.size();
      for (Eigen::Index i = 0; i < size; ++i) {
        d[i] = a[i] > Scalar(0) ? d[i] : Scalar(0);
      }
    }
  }
}

template <typename Scalar>
void Mlp<Scalar>::BackwardKernel(const ConstMatrixRef& grad_outputs, bool add) {
  if constexpr (kUseKernel<Scalar>) {
    const int n = num_layers();
    const int batch = static_cast<int>(activations_[0].cols());
    float* scratch = kernel_scratch_.data();
    for (int l = n - 1; l >= 0; --l) {
      const int fan_in = sizes_[l];
      const int fan_out = sizes_[l + 1];
      const float* delta =
          l == n - 1 ? grad_outputs.data() : deltas_[l].data();
      const std::ptrdiff_t ld_delta =
          l == n - 1 ? grad_outputs.outerStride() : fan_out;
      const float* a_prev = activations_[l].data();
      float* dw = grads_.data() + WeightOffset(l);
      float* db = grads_.data() + BiasOffset(l);
      // dW = delta * a_prev^T, summed over the batch in order.
      internal::GemmArgs g;
      g.p = batch;
      if (fan_out >= 16 || fan_out >= fan_in) {
        g.m = fan_out;
        g.n = fan_in;
        g.l = delta;
        g.ldl = ld_delta;
        g.r = a_prev;
        g.rk = fan_in;
        g.rn = 1;
        g.c = dw;
        g.ldc = fan_out;
        g.accumulate = add;
        internal::Gemm(g);
      } else {
        // Narrow output layer: dW^T = a_prev * delta^T keeps the vector
        // lanes full, then transpose into place.
        g.m = fan_in;
        g.n = fan_out;
        g.l = a_prev;
        g.ldl = fan_in;
        g.r = delta;
        g.rk = ld_delta;
        g.rn = 1;
        g.c = scratch;
        g.ldc = fan_in;
        internal::Gemm(g);
        for (int k = 0; k < fan_in; ++k) {
          for (int o = 0; o < fan_out; ++o) {
            const float v = scratch[k + static_cast<std::ptrdiff_t>(o) * fan_in];
            float& d = dw[o + static_cast<std::ptrdiff_t>(k) * fan_out];
            d = add ? d + v : v;
          }
        }
      }
      // db = sum of delta's columns, in batch order.
      float* sum = scratch;
      std::fill(sum, sum + fan_out, 0.0f);
      for (int j = 0; j < batch; ++j) {
        const float* col = delta + j * ld_delta;
        for (int o = 0; o < fan_out; ++o) sum[o] += col[o];
      }
      for (int o = 0; o < fan_out; ++o) db[o] = add ? db[o] + sum[o] : sum[o];
      if (l > 0) {
        // delta_prev = (W^T delta) masked by ReLU'(z_prev) = [a_prev > 0].
        internal::Transpose(params_.data() + WeightOffset(l), fan_out, fan_in, scratch);
        internal::GemmArgs d;
        d.m = fan_in;
        d.n = batch;
        d.p = fan_out;
        d.l = scratch;
        d.ldl = fan_in;
        d.r = delta;
        d.rk = 1;
        d.rn = ld_delta;
        d.c = deltas_[l - 1].data();
        d.ldc = fan_in;
        d.epilogue = internal::Epilogue::kReluMask;
        d.mask = a_prev;
        d.ldm = fan_in;
        internal::Gemm(d);
      }
    }
  }
  (void)grad_outputs;
  (void)add;
}

template <typename Scalar>
void Mlp<Scalar>::Predict(const ConstMatrixRef& inputs, Matrix* outputs) const {
  QPOLE_CHECK_EQ(inputs.rows(), static_cast<Eigen::Index>(input_size()));
  QPOLE_CHECK_GE(inputs.cols(), 1);
  internal::ScopedFlushDenormals flush;
  const Eigen::Index batch = inputs.cols();
  ResizeBatch(predict_scratch_, batch);
  outputs->resize(output_size(), batch);
  const int n = num_layers();
  if constexpr (kUseKernel<Scalar>) {
    for (int l = 0; l < n; ++l) {
      const bool hidden = l + 1 < n;
      const float* in = l == 0 ? inputs.data() : predict_scratch_[l - 1].data();
      const std::ptrdiff_t ld = l == 0 ? inputs.outerStride() : sizes_[l];
      KernelDense(params_.data() + WeightOffset(l),
                  params_.data() + BiasOffset(l), sizes_[l + 1], sizes_[l], in,
                  ld, static_cast<int>(batch), hidden,
                  hidden ? predict_scratch_[l].data() : outputs->data());
    }
    return;
  }
  for (int l = 0; l < n; ++l) {
    Matrix* z = (l + 1 < n) ? &predict_scratch_[l] : outputs;
    if (l == 0) {
      DenseForward<Scalar>(Weights(l), Biases(l), inputs, l + 1 < n, z);
    } else {
      DenseForward<Scalar>(Weights(l), Biases(l), predict_scratch_[l - 1],
                           l + 1 < n, z);
    }
  }
}

template <typename Scalar>
std::span<const Scalar> Mlp<Scalar>::PredictOne(
    std::span<const Scalar> state) const {
  QPOLE_CHECK_EQ(state.size(), static_cast<size_t>(input_size()));
  const int n = num_layers();
  const Scalar* in = state.data();
  Scalar* bufs[2] = {single_a_.data(), single_b_.data()};
  Scalar* out = bufs[0];
  if constexpr (kUseKernel<Scalar>) {
    // The batch kernel on one column: the same values as Predict, bit for
    // bit (subnormals aside: this path keeps the caller's FP mode).
    for (int l = 0; l < n; ++l) {
      out = bufs[l & 1];
      KernelDense(params_.data() + WeightOffset(l),
                  params_.data() + BiasOffset(l), sizes_[l + 1], sizes_[l], in,
                  sizes_[l], 1, l + 1 < n, out);
      in = out;
    }
    return {out, static_cast<size_t>(output_size())};
  }
  for (int l = 0; l < n; ++l) {
    const int fan_in = sizes_[l];
    const int fan_out = sizes_[l + 1];
    out = bufs[l & 1];
    const Scalar* w = params_.data() + WeightOffset(l);
    const Scalar* b = params_.data() + BiasOffset(l);
    // out = b + sum_j W[:, j] * in[j]: column-major axpy, vectorised over
    // the outputs.
    std::copy(b, b + fan_out, out);
    for (int j = 0; j < fan_in; ++j) {
      const Scalar x = in[j];
      const Scalar* col = w + static_cast<size_t>(j) * fan_out;
      for (int i = 0; i < fan_out; ++i) out[i] += col[i] * x;
    }
    if (l + 1 < n) {
      for (int i = 0; i < fan_out; ++i) out[i] = std::max(out[i], Scalar(0));
    }
    in = out;
  }
  return {out, static_cast<size_t>(output_size())};
}

template <typename Scalar>
int Mlp<Scalar>::GreedyAction(std::span<const Scalar> state) const {
  std::span<const Scalar> q = PredictOne(state);
  int best = 0;
  for (int i = 1; i < static_cast<int>(q.size()); ++i) {
    // `!(q[best] >= q[i])` would prefer NaN; numbers beat NaN here.
    if (q[i] > q[best] || (std::isnan(q[best]) && !std::isnan(q[i]))) best = i;
  }
  return best;
}

template <typename Scalar>
void Mlp<Scalar>::SoftUpdateFrom(const Mlp& online, Scalar tau) {
  QPOLE_CHECK(online.sizes_ == sizes_);
  QPOLE_CHECK(tau >= Scalar(0) && tau <= Scalar(1));
  const Scalar keep = Scalar(1) - tau;
  for (size_t i = 0; i < params_.size(); ++i) {
    params_[i] = params_[i] * keep + tau * online.params_[i];
  }
}

template <typename Scalar>
void Mlp<Scalar>::CopyParametersFrom(const Mlp& other) {
  QPOLE_CHECK(other.sizes_ == sizes_);
  std::copy(other.params_.begin(), other.params_.end(), params_.begin());
}

template <typename Scalar>
void Mlp<Scalar>::Save(BinaryWriter& out) const {
  out.PutString(kTag);
  out.Put<uint32_t>(kFormatVersion);
  out.Put<uint32_t>(sizeof(Scalar));
  std::vector<int32_t> sizes(sizes_.begin(), sizes_.end());
  out.PutVector(sizes);
  out.PutVector(params_);
}

template <typename Scalar>
Mlp<Scalar> Mlp<Scalar>::Load(BinaryReader& in, int inputs, int outputs) {
  const std::string& what = in.what();
  if (in.GetString() != kTag) throw Error(what + ": not a network (bad tag)");
  const uint32_t version = in.Get<uint32_t>();
  if (version != kFormatVersion) {
    throw Error(what + ": network format version " + std::to_string(version) +
                ", expected " + std::to_string(kFormatVersion));
  }
  const uint32_t scalar_size = in.Get<uint32_t>();
  if (scalar_size != sizeof(Scalar)) {
    throw Error(what + ": network stored with " + std::to_string(scalar_size) +
                "-byte scalars, expected " + std::to_string(sizeof(Scalar)));
  }
  std::vector<int32_t> sizes32 = in.GetVector<int32_t>(kMaxLayers);
  std::vector<int> sizes(sizes32.begin(), sizes32.end());
  try {
    ValidateSizes(sizes);
  } catch (const Error& e) {
    throw Error(what + ": corrupt network (" + e.what() + ")");
  }
  if ((inputs > 0 && sizes.front() != inputs) ||
      (outputs > 0 && sizes.back() != outputs)) {
    throw Error(what + ": network has " + std::to_string(sizes.front()) +
                " inputs and " + std::to_string(sizes.back()) +
                " outputs, expected " +
                (inputs > 0 ? std::to_string(inputs) : std::string("any")) +
                " and " +
                (outputs > 0 ? std::to_string(outputs) : std::string("any")));
  }
  // Bound the allocation by the bytes the file holds before making the
  // network: hostile sizes could ask for terabytes.
  uint64_t needed = 0;
  for (size_t l = 0; l + 1 < sizes.size(); ++l) {
    needed += static_cast<uint64_t>(sizes[l]) * static_cast<uint64_t>(sizes[l + 1]) +
              static_cast<uint64_t>(sizes[l + 1]);
  }
  if (needed > in.remaining() / sizeof(Scalar)) {
    throw Error(what + ": corrupt network (layer sizes need " +
                std::to_string(needed) + " parameters, the file holds fewer)");
  }
  Mlp net(std::move(sizes));
  std::vector<Scalar> params = in.GetVector<Scalar>(needed);
  if (params.size() != net.params_.size()) {
    throw Error(what + ": corrupt network (" + std::to_string(params.size()) +
                " parameters for layer sizes needing " +
                std::to_string(net.params_.size()) + ")");
  }
  for (size_t i = 0; i < params.size(); ++i) {
    if (!std::isfinite(params[i])) {
      throw Error(what + ": corrupt network (parameter " + std::to_string(i) +
                  " is not finite)");
    }
  }
  net.params_ = std::move(params);
  return net;
}

template <typename Scalar>
std::string Mlp<Scalar>::KerasSummary(std::string_view model_name) const {
  // keras.utils.layer_utils.print_summary (TF 2.9+): line_length 65, column
  // ends at 29, 55, 65; each row starts with a space, columns are separated
  // by at least two spaces, and an empty row follows each layer.
  constexpr int kLineLength = 65;
  constexpr int kEnds[3] = {29, 55, 65};
  auto row = [&](const std::string& a, const std::string& b,
                 const std::string& c) {
    const std::string* fields[3] = {&a, &b, &c};
    std::string out = " ";
    for (int col = 0; col < 3; ++col) {
      out += *fields[col];
      if (col < 2) out += "  ";
      if (static_cast<int>(out.size()) < kEnds[col]) {
        out.append(kEnds[col] - out.size(), ' ');
      }
    }
    return out + "\n";
  };
  const std::string rule = std::string(kLineLength, '_') + "\n";
  const std::string rule_eq = std::string(kLineLength, '=') + "\n";
  std::string s;
  s += "Model: \"" + std::string(model_name) + "\"\n";
  s += rule;
  s += row("Layer (type)", "Output Shape", "Param #");
  s += rule_eq;
  for (int l = 0; l < num_layers(); ++l) {
    const std::string name = l == 0 ? "dense" : "dense_" + std::to_string(l);
    const size_t count = static_cast<size_t>(sizes_[l]) * sizes_[l + 1] +
                         sizes_[l + 1];
    s += row(name + " (Dense)", "(None, " + std::to_string(sizes_[l + 1]) + ")",
             std::to_string(count));
    s += std::string(kLineLength, ' ') + "\n";
  }
  s += rule_eq;
  // Keras formats the totals with thousands separators ("{:,}").
  auto with_commas = [](size_t v) {
    std::string digits = std::to_string(v);
    std::string out;
    for (size_t i = 0; i < digits.size(); ++i) {
      if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
      out += digits[i];
    }
    return out;
  };
  s += "Total params: " + with_commas(params_.size()) + "\n";
  s += "Trainable params: " + with_commas(params_.size()) + "\n";
  s += "Non-trainable params: 0\n";
  s += rule;
  return s;
}

template class Mlp<float>;
template class Mlp<double>;

}  // namespace qpole
