#include "nn/noisy_mlp.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace qpole {

namespace {
// The Mlp that holds the effective weights; its own initial values are
// overwritten before any use, so any fixed generator will do.
template <typename Scalar>
Mlp<Scalar> Holder(std::vector<int> sizes) {
  Pcg64 unused(0);
  return Mlp<Scalar>(std::move(sizes), InitScheme::kGlorotUniform, unused);
}
}  // namespace

template <typename Scalar>
NoisyMlp<Scalar>::NoisyMlp(std::vector<int> layer_sizes)
    : net_(Holder<Scalar>(std::move(layer_sizes))) {
  const size_t n = net_.num_parameters();
  params_.assign(2 * n, Scalar(0));
  grads_.assign(2 * n, Scalar(0));
  size_t factors = 0;
  const std::vector<int>& s = net_.layer_sizes();
  for (size_t l = 0; l + 1 < s.size(); ++l) factors += static_cast<size_t>(s[l] + s[l + 1]);
  factors_.assign(factors, Scalar(0));
  normals_.resize(factors);
}

template <typename Scalar>
NoisyMlp<Scalar>::NoisyMlp(std::vector<int> layer_sizes, double sigma0, Pcg64& rng)
    : NoisyMlp(std::move(layer_sizes)) {
  QPOLE_CHECK(sigma0 >= 0.0);
  const std::vector<int>& s = net_.layer_sizes();
  const size_t n = net_.num_parameters();
  size_t k = 0;
  for (size_t l = 0; l + 1 < s.size(); ++l) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(s[l]));
    const size_t count = static_cast<size_t>(s[l]) * s[l + 1] + s[l + 1];
    for (size_t i = 0; i < count; ++i, ++k) {
      params_[k] = static_cast<Scalar>(rng.Uniform(-bound, bound));
      params_[n + k] = static_cast<Scalar>(sigma0 * bound);
    }
  }
  QPOLE_CHECK_EQ(k, n);
}

template <typename Scalar>
void NoisyMlp<Scalar>::Resample(Pcg64& rng) {
  // Per layer eps_in (p normals) then eps_out (q): one run of draws in the
  // order of factors_.
  rng.FillNormal(normals_);
  for (size_t k = 0; k < factors_.size(); ++k) {
    factors_[k] = static_cast<Scalar>(NoiseScale(normals_[k]));
  }
  mean_weights_ = false;
  stale_ = true;
  eps_stale_ = true;
}

template <typename Scalar>
void NoisyMlp<Scalar>::UseMeanWeights() {
  // Already the mean weights: nothing to redo (greedy steps call this every
  // step; a change of parameters marks them stale by itself).
  if (mean_weights_) return;
  std::fill(factors_.begin(), factors_.end(), Scalar(0));
  mean_weights_ = true;
  stale_ = true;
  eps_stale_ = true;
}

template <typename Scalar>
template <typename Visit>
void NoisyMlp<Scalar>::ForEachNoise(Visit visit) const {
  // eps_W(j, i) = f(eps_out_j) f(eps_in_i), eps_b(j) = f(eps_out_j), in the
  // Mlp's layout (W column-major: input i's column is q consecutive
  // outputs, then the q biases). Each run of q is visited as
  // (offset, q, f(eps_out), factor), the factor 1 for the biases: x * 1 is
  // x exactly, so one loop serves both.
  const std::vector<int>& s = net_.layer_sizes();
  const Scalar* in = factors_.data();
  size_t k = 0;
  for (size_t l = 0; l + 1 < s.size(); ++l) {
    const size_t p = static_cast<size_t>(s[l]), q = static_cast<size_t>(s[l + 1]);
    const Scalar* out = in + p;
    for (size_t i = 0; i < p; ++i, k += q) visit(k, q, out, in[i]);
    visit(k, q, out, Scalar(1));
    k += q;
    in += p + q;
  }
}

template <typename Scalar>
std::span<const Scalar> NoisyMlp<Scalar>::noise() const {
  if (eps_stale_) {
    eps_.resize(net_.num_parameters());
    ForEachNoise([this](size_t k, size_t q, const Scalar* out, Scalar in) {
      for (size_t j = 0; j < q; ++j) eps_[k + j] = out[j] * in;
    });
    eps_stale_ = false;
  }
  return eps_;
}

template <typename Scalar>
void NoisyMlp<Scalar>::Apply() {
  // Parameters change only through the mutable parameters() span (which
  // sets stale_) and the members that set it; otherwise the effective
  // weights are those of the last pass (greedy steps reuse them).
  if (!stale_) return;
  Scalar* w = net_.parameters().data();
  const Scalar* mu = params_.data();
  const Scalar* sigma = mu + net_.num_parameters();
  ForEachNoise([&](size_t k, size_t q, const Scalar* out, Scalar in) {
    for (size_t j = k; j < k + q; ++j) w[j] = mu[j] + sigma[j] * (out[j - k] * in);
  });
  stale_ = false;
}

template <typename Scalar>
const typename NoisyMlp<Scalar>::Matrix& NoisyMlp<Scalar>::Forward(
    const ConstMatrixRef& inputs) {
  Apply();
  return net_.Forward(inputs);
}

template <typename Scalar>
void NoisyMlp<Scalar>::Backward(const ConstMatrixRef& grad_outputs) {
  net_.Backward(grad_outputs);
  const Scalar* g = net_.gradients().data();
  const size_t n = net_.num_parameters();
  std::copy(g, g + n, grads_.begin());
  Scalar* g_sigma = grads_.data() + n;
  ForEachNoise([&](size_t k, size_t q, const Scalar* out, Scalar in) {
    for (size_t j = k; j < k + q; ++j) g_sigma[j] = g[j] * (out[j - k] * in);
  });
}

template <typename Scalar>
void NoisyMlp<Scalar>::Predict(const ConstMatrixRef& inputs, Matrix* outputs) {
  Apply();
  net_.Predict(inputs, outputs);
}

template <typename Scalar>
std::span<const Scalar> NoisyMlp<Scalar>::PredictOne(std::span<const Scalar> state) {
  Apply();
  return net_.PredictOne(state);
}

template <typename Scalar>
void NoisyMlp<Scalar>::SoftUpdateFrom(const NoisyMlp& online, Scalar tau) {
  QPOLE_CHECK(online.layer_sizes() == layer_sizes());
  QPOLE_CHECK(tau >= Scalar(0) && tau <= Scalar(1));
  const Scalar keep = Scalar(1) - tau;
  for (size_t i = 0; i < params_.size(); ++i) {
    params_[i] = params_[i] * keep + tau * online.params_[i];
  }
  stale_ = true;
}

template <typename Scalar>
void NoisyMlp<Scalar>::CopyParametersFrom(const NoisyMlp& other) {
  QPOLE_CHECK(other.layer_sizes() == layer_sizes());
  params_ = other.params_;
  stale_ = true;
}

namespace {
constexpr char kTag[] = "qpole.NoisyMlp";
constexpr uint32_t kNoisyVersion = 1;
}  // namespace

template <typename Scalar>
void NoisyMlp<Scalar>::Save(BinaryWriter& out) const {
  out.PutString(kTag);
  out.Put<uint32_t>(kNoisyVersion);
  out.Put<uint32_t>(sizeof(Scalar));
  std::vector<int32_t> sizes(layer_sizes().begin(), layer_sizes().end());
  out.PutVector(sizes);
  out.PutVector(params_);
}

template <typename Scalar>
NoisyMlp<Scalar> NoisyMlp<Scalar>::Load(BinaryReader& in) {
  if (in.GetString() != kTag) throw Error(in.what() + ": corrupt (not a noisy network)");
  const uint32_t version = in.Get<uint32_t>();
  if (version != kNoisyVersion) {
    throw Error(in.what() + ": noisy network format version " + std::to_string(version) +
                ", this build reads version " + std::to_string(kNoisyVersion));
  }
  if (in.Get<uint32_t>() != sizeof(Scalar)) {
    throw Error(in.what() + ": corrupt (noisy network scalar type)");
  }
  std::vector<int32_t> sizes = in.GetVector<int32_t>(64);
  if (sizes.size() < 2) throw Error(in.what() + ": corrupt (noisy network layers)");
  for (int32_t s : sizes) {
    if (s < 1 || s > 65536) throw Error(in.what() + ": corrupt (noisy layer size)");
  }
  NoisyMlp net(std::vector<int>(sizes.begin(), sizes.end()));
  std::vector<Scalar> params = in.GetVector<Scalar>(net.params_.size());
  if (params.size() != net.params_.size()) {
    throw Error(in.what() + ": corrupt (noisy network parameter count)");
  }
  net.params_ = std::move(params);
  return net;
}

template <typename Scalar>
std::string NoisyMlp<Scalar>::Summary() const {
  return net_.KerasSummary() + "Noisy layers (factorised Gaussian): mu and sigma per weight, " +
         std::to_string(params_.size()) + " parameters\n";
}

template class NoisyMlp<float>;
template class NoisyMlp<double>;

}  // namespace qpole
