#include "nn/noisy_mlp.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace qpole {

double NoiseScale(double x) {
  const double r = std::sqrt(std::abs(x));
  return x < 0 ? -r : r;
}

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
  eps_.assign(n, Scalar(0));
  int widest = 0;
  for (int s : net_.layer_sizes()) widest = std::max(widest, s);
  eps_in_.resize(static_cast<size_t>(widest));
  eps_out_.resize(static_cast<size_t>(widest));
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
  const std::vector<int>& s = net_.layer_sizes();
  size_t k = 0;
  for (size_t l = 0; l + 1 < s.size(); ++l) {
    const int p = s[l], q = s[l + 1];
    for (int i = 0; i < p; ++i) eps_in_[i] = static_cast<Scalar>(NoiseScale(rng.Normal()));
    for (int j = 0; j < q; ++j) eps_out_[j] = static_cast<Scalar>(NoiseScale(rng.Normal()));
    for (int i = 0; i < p; ++i) {
      for (int j = 0; j < q; ++j) eps_[k++] = eps_out_[j] * eps_in_[i];
    }
    for (int j = 0; j < q; ++j) eps_[k++] = eps_out_[j];
  }
  stale_ = true;
}

template <typename Scalar>
void NoisyMlp<Scalar>::UseMeanWeights() {
  std::fill(eps_.begin(), eps_.end(), Scalar(0));
  stale_ = true;
}

template <typename Scalar>
void NoisyMlp<Scalar>::Apply() {
  // Parameters change only through the mutable parameters() span (which
  // sets stale_) and the members that set it; otherwise the effective
  // weights are those of the last pass (greedy steps reuse them).
  if (!stale_) return;
  std::span<Scalar> w = net_.parameters();
  const size_t n = w.size();
  for (size_t i = 0; i < n; ++i) w[i] = params_[i] + params_[n + i] * eps_[i];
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
  std::span<const Scalar> g = net_.gradients();
  const size_t n = g.size();
  for (size_t i = 0; i < n; ++i) {
    grads_[i] = g[i];
    grads_[n + i] = g[i] * eps_[i];
  }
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
