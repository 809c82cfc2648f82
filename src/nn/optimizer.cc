#include "nn/optimizer.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "core/error.h"
#include "core/format.h"
#include "nn/flush_denormals.h"
#include "nn/kernel.h"

namespace qpole {
namespace {

constexpr uint32_t kFormatVersion = 1;

void RequireRange(const char* key, double value, double lo, bool lo_open,
                  double hi, bool hi_open) {
  const bool ok = (lo_open ? value > lo : value >= lo) &&
                  (hi_open ? value < hi : value <= hi);
  if (!ok || std::isnan(value)) {
    throw Error(std::string(key) + " = " + FormatNumber(value) + ": must be in " +
                (lo_open ? "(" : "[") + FormatNumber(lo) + ", " +
                (std::isinf(hi) ? std::string("inf") : FormatNumber(hi)) +
                (hi_open ? ")" : "]"));
  }
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// Common header of every optimiser's saved state.
void PutHeader(BinaryWriter& out, std::string_view tag, size_t scalar_size,
               uint64_t n, int64_t t) {
  out.PutString(tag);
  out.Put<uint32_t>(kFormatVersion);
  out.Put<uint32_t>(static_cast<uint32_t>(scalar_size));
  out.Put<uint64_t>(n);
  out.Put<int64_t>(t);
}

int64_t GetHeader(BinaryReader& in, std::string_view tag, size_t scalar_size,
                  uint64_t n) {
  const std::string& what = in.what();
  const std::string got = in.GetString();
  if (got != tag) {
    throw Error(what + ": optimizer state is '" + got + "', expected '" +
                std::string(tag) + "'");
  }
  const uint32_t version = in.Get<uint32_t>();
  if (version != kFormatVersion) {
    throw Error(what + ": optimizer format version " + std::to_string(version) +
                ", expected " + std::to_string(kFormatVersion));
  }
  const uint32_t size = in.Get<uint32_t>();
  if (size != scalar_size) {
    throw Error(what + ": optimizer state has " + std::to_string(size) +
                "-byte scalars, expected " + std::to_string(scalar_size));
  }
  const uint64_t got_n = in.Get<uint64_t>();
  if (got_n != n) {
    throw Error(what + ": optimizer state is for " + std::to_string(got_n) +
                " parameters, the network has " + std::to_string(n));
  }
  const int64_t t = in.Get<int64_t>();
  if (t < 0) throw Error(what + ": corrupt optimizer state (negative step)");
  return t;
}

void RequireSame(const std::string& what, const char* key, double saved,
                 double current) {
  // Bitwise comparison: a resumed run must use the very same value.
  if (std::memcmp(&saved, &current, sizeof(double)) != 0) {
    throw Error(what + ": checkpoint has " + key + " = " + FormatNumber(saved) +
                " but the configuration says " + FormatNumber(current));
  }
}

template <typename Scalar>
void GetExactVector(BinaryReader& in, std::vector<Scalar>* v) {
  std::vector<Scalar> got = in.GetVector<Scalar>();
  if (got.size() != v->size()) {
    throw Error(in.what() + ": corrupt optimizer state (buffer of " +
                std::to_string(got.size()) + " values, expected " +
                std::to_string(v->size()) + ")");
  }
  *v = std::move(got);
}

// One pass of Adam over n parameters; vectorised by the compiler (this file
// is built with -fno-math-errno so that std::sqrt becomes the exact vector
// square root). kTorch: theta -= step * m / (sqrt(v) / c + eps); otherwise
// theta -= step * m / (sqrt(v) + eps). Callers run it under
// ScopedFlushDenormals: moments of parameters with zero gradient otherwise
// decay into subnormals and stay there, which made a 4-256-256-2 update
// twice as slow.
template <typename Scalar, bool kTorch>
[[gnu::always_inline]] inline void AdamKernel(Scalar* __restrict p, const Scalar* __restrict g,
                Scalar* __restrict m, Scalar* __restrict v, size_t n,
                Scalar one_minus_b1, Scalar one_minus_b2, Scalar step,
                Scalar c, Scalar eps) {
  for (size_t i = 0; i < n; ++i) {
    const Scalar mi = m[i] + (g[i] - m[i]) * one_minus_b1;
    const Scalar vi = v[i] + (g[i] * g[i] - v[i]) * one_minus_b2;
    m[i] = mi;
    v[i] = vi;
    if constexpr (kTorch) {
      p[i] -= step * mi / (std::sqrt(vi) / c + eps);
    } else {
      p[i] -= step * mi / (std::sqrt(vi) + eps);
    }
  }
}

// The float Adam loop compiled for each instruction set of nn/kernel.h and
// run on the one in use. The loop is element-wise (no reduction), written
// without contraction (-ffp-contract=off) and its operations (+ - * / and
// sqrt) are correctly rounded in every vector width, so each compiles to
// the same IEEE-754 operations per element: the same bits (checked by
// tests/checksums.sh with each kernel forced). Baseline SSE code made the
// 4-64-64-2 update ~10 % slower than the -march=native build before.
template <bool kTorch>
void AdamFloat(float* __restrict p, const float* __restrict g,
               float* __restrict m, float* __restrict v, size_t n,
               float one_minus_b1, float one_minus_b2, float step, float c,
               float eps) {
  AdamKernel<float, kTorch>(p, g, m, v, n, one_minus_b1, one_minus_b2, step, c, eps);
}
#ifdef QPOLE_NN_X86_KERNELS
template <bool kTorch>
[[gnu::target("avx2")]] void AdamFloatAvx2(float* __restrict p, const float* __restrict g,
                                           float* __restrict m, float* __restrict v, size_t n,
                                           float one_minus_b1, float one_minus_b2, float step,
                                           float c, float eps) {
  AdamKernel<float, kTorch>(p, g, m, v, n, one_minus_b1, one_minus_b2, step, c, eps);
  __builtin_ia32_vzeroupper();
}
template <bool kTorch>
[[gnu::target("avx512f")]] void AdamFloatAvx512(float* __restrict p, const float* __restrict g,
                                                float* __restrict m, float* __restrict v,
                                                size_t n, float one_minus_b1,
                                                float one_minus_b2, float step, float c,
                                                float eps) {
  AdamKernel<float, kTorch>(p, g, m, v, n, one_minus_b1, one_minus_b2, step, c, eps);
  __builtin_ia32_vzeroupper();
}
#endif

template <typename Scalar, bool kTorch>
void AdamDispatch(Scalar* p, const Scalar* g, Scalar* m, Scalar* v, size_t n,
                  Scalar one_minus_b1, Scalar one_minus_b2, Scalar step, Scalar c,
                  Scalar eps) {
  if constexpr (std::is_same_v<Scalar, float>) {
#ifdef QPOLE_NN_X86_KERNELS
    switch (ActiveNnKernel()) {
      case NnKernel::kAvx512:
        return AdamFloatAvx512<kTorch>(p, g, m, v, n, one_minus_b1, one_minus_b2, step, c, eps);
      case NnKernel::kAvx2:
        return AdamFloatAvx2<kTorch>(p, g, m, v, n, one_minus_b1, one_minus_b2, step, c, eps);
      case NnKernel::kGeneric:
        break;
    }
#endif
    AdamFloat<kTorch>(p, g, m, v, n, one_minus_b1, one_minus_b2, step, c, eps);
  } else {
    AdamKernel<Scalar, kTorch>(p, g, m, v, n, one_minus_b1, one_minus_b2, step, c, eps);
  }
}

// base^n by binary exponentiation (multiplications only, in a fixed order),
// instead of std::pow: glibc picks pow's code by CPU (an FMA variant), and
// its results are not correctly rounded, so they could differ between CPUs.
// REQUIRES: n >= 0.
double PowInt(double base, int64_t n) {
  double result = 1.0;
  double square = base;
  while (n > 0) {
    if (n & 1) result *= square;
    n >>= 1;
    if (n > 0) square *= square;
  }
  return result;
}

}  // namespace

void AdamConfig::Validate() const {
  RequireRange("adam.learning_rate", learning_rate, 0.0, true, kInf, true);
  RequireRange("adam.beta1", beta1, 0.0, false, 1.0, true);
  RequireRange("adam.beta2", beta2, 0.0, false, 1.0, true);
  RequireRange("adam.epsilon", epsilon, 0.0, true, kInf, true);
  if (epsilon_mode != AdamEpsilonMode::kKeras &&
      epsilon_mode != AdamEpsilonMode::kPyTorch) {
    throw Error("adam.epsilon_mode: must be keras or pytorch");
  }
}

void SgdConfig::Validate() const {
  RequireRange("sgd.learning_rate", learning_rate, 0.0, true, kInf, true);
  RequireRange("sgd.momentum", momentum, 0.0, false, 1.0, true);
}

template <typename Scalar>
Adam<Scalar>::Adam(size_t num_parameters, const AdamConfig& config)
    : config_(config), learning_rate_(config.learning_rate), m_(num_parameters, Scalar(0)),
      v_(num_parameters, Scalar(0)) {
  config_.Validate();
}

template <typename Scalar>
void Adam<Scalar>::Step(std::span<Scalar> params,
                        std::span<const Scalar> grads) {
  QPOLE_CHECK_EQ(params.size(), m_.size());
  QPOLE_CHECK_EQ(grads.size(), m_.size());
  internal::ScopedFlushDenormals flush;
  ++t_;
  const double bc1 = 1.0 - PowInt(config_.beta1, t_);
  const double bc2 = 1.0 - PowInt(config_.beta2, t_);
  const Scalar one_minus_b1 = static_cast<Scalar>(1.0 - config_.beta1);
  const Scalar one_minus_b2 = static_cast<Scalar>(1.0 - config_.beta2);
  const Scalar eps = static_cast<Scalar>(config_.epsilon);
  const bool keras = config_.epsilon_mode == AdamEpsilonMode::kKeras;
  if (keras) {
    const Scalar lr_t = static_cast<Scalar>(learning_rate_ *
                                            std::sqrt(bc2) / bc1);
    AdamDispatch<Scalar, false>(params.data(), grads.data(), m_.data(),
                              v_.data(), m_.size(), one_minus_b1, one_minus_b2,
                              lr_t, Scalar(1), eps);
  } else {
    const Scalar step_size = static_cast<Scalar>(learning_rate_ / bc1);
    const Scalar bc2_sqrt = static_cast<Scalar>(std::sqrt(bc2));
    AdamDispatch<Scalar, true>(params.data(), grads.data(), m_.data(), v_.data(),
                             m_.size(), one_minus_b1, one_minus_b2, step_size,
                             bc2_sqrt, eps);
  }
}

template <typename Scalar>
void Adam<Scalar>::set_learning_rate(double rate) {
  QPOLE_CHECK(rate >= 0.0);
  learning_rate_ = rate;
}

template <typename Scalar>
void Adam<Scalar>::Save(BinaryWriter& out) const {
  PutHeader(out, "qpole.Adam", sizeof(Scalar), m_.size(), t_);
  out.Put<double>(config_.learning_rate);
  out.Put<double>(config_.beta1);
  out.Put<double>(config_.beta2);
  out.Put<double>(config_.epsilon);
  out.Put<uint32_t>(config_.epsilon_mode == AdamEpsilonMode::kKeras ? 0 : 1);
  out.PutVector(m_);
  out.PutVector(v_);
}

template <typename Scalar>
void Adam<Scalar>::Load(BinaryReader& in) {
  const int64_t t = GetHeader(in, "qpole.Adam", sizeof(Scalar), m_.size());
  const std::string& what = in.what();
  RequireSame(what, "adam.learning_rate", in.Get<double>(),
              config_.learning_rate);
  RequireSame(what, "adam.beta1", in.Get<double>(), config_.beta1);
  RequireSame(what, "adam.beta2", in.Get<double>(), config_.beta2);
  RequireSame(what, "adam.epsilon", in.Get<double>(), config_.epsilon);
  const uint32_t mode = in.Get<uint32_t>();
  const uint32_t want =
      config_.epsilon_mode == AdamEpsilonMode::kKeras ? 0 : 1;
  if (mode != want) {
    throw Error(what + ": checkpoint has a different adam.epsilon_mode");
  }
  std::vector<Scalar> m = m_, v = v_;
  GetExactVector(in, &m);
  GetExactVector(in, &v);
  t_ = t;
  m_ = std::move(m);
  v_ = std::move(v);
}

template <typename Scalar>
Sgd<Scalar>::Sgd(size_t num_parameters, const SgdConfig& config)
    : config_(config), learning_rate_(config.learning_rate), n_(num_parameters) {
  config_.Validate();
  if (config_.momentum != 0.0) buf_.assign(n_, Scalar(0));
}

template <typename Scalar>
void Sgd<Scalar>::Step(std::span<Scalar> params,
                       std::span<const Scalar> grads) {
  QPOLE_CHECK_EQ(params.size(), n_);
  QPOLE_CHECK_EQ(grads.size(), n_);
  internal::ScopedFlushDenormals flush;
  const Scalar lr = static_cast<Scalar>(learning_rate_);
  if (buf_.empty()) {
    for (size_t i = 0; i < n_; ++i) params[i] -= lr * grads[i];
  } else {
    const Scalar mu = static_cast<Scalar>(config_.momentum);
    if (t_ == 0) {
      for (size_t i = 0; i < n_; ++i) buf_[i] = grads[i];
    } else {
      for (size_t i = 0; i < n_; ++i) buf_[i] = mu * buf_[i] + grads[i];
    }
    for (size_t i = 0; i < n_; ++i) params[i] -= lr * buf_[i];
  }
  ++t_;
}

template <typename Scalar>
void Sgd<Scalar>::set_learning_rate(double rate) {
  QPOLE_CHECK(rate >= 0.0);
  learning_rate_ = rate;
}

template <typename Scalar>
void Sgd<Scalar>::Save(BinaryWriter& out) const {
  PutHeader(out, "qpole.Sgd", sizeof(Scalar), n_, t_);
  out.Put<double>(config_.learning_rate);
  out.Put<double>(config_.momentum);
  out.PutVector(buf_);
}

template <typename Scalar>
void Sgd<Scalar>::Load(BinaryReader& in) {
  const int64_t t = GetHeader(in, "qpole.Sgd", sizeof(Scalar), n_);
  const std::string& what = in.what();
  RequireSame(what, "sgd.learning_rate", in.Get<double>(),
              config_.learning_rate);
  RequireSame(what, "sgd.momentum", in.Get<double>(), config_.momentum);
  std::vector<Scalar> buf = buf_;
  GetExactVector(in, &buf);
  t_ = t;
  buf_ = std::move(buf);
}

template <typename Scalar>
double ClipGradientNorm(std::span<Scalar> grads, double max_norm) {
  QPOLE_CHECK(!std::isnan(max_norm));
  // A fixed summation order, whatever the CPU or vector width: element i
  // goes to partial sum i % 8 (in index order), then the partial sums are
  // added pairwise ((0+1)+(2+3))+((4+5)+(6+7)). Eight independent chains
  // keep the loop fast without letting the compiler reorder anything.
  constexpr size_t kParts = 8;
  double part[kParts] = {};
  const size_t n = grads.size();
  const size_t whole = n - n % kParts;
  for (size_t i = 0; i < whole; i += kParts) {
    for (size_t q = 0; q < kParts; ++q) {
      const double x = grads[i + q];
      part[q] += x * x;
    }
  }
  for (size_t i = whole; i < n; ++i) {
    const double x = grads[i];
    part[i % kParts] += x * x;
  }
  const double sum = ((part[0] + part[1]) + (part[2] + part[3])) +
                     ((part[4] + part[5]) + (part[6] + part[7]));
  const double norm = std::sqrt(sum);
  if (max_norm > 0.0 && !std::isinf(max_norm)) {
    const double coef = max_norm / (norm + 1e-6);
    if (coef < 1.0) {
      const Scalar c = static_cast<Scalar>(coef);
      for (Scalar& x : grads) x *= c;
    }
  }
  return norm;
}

template class Adam<float>;
template class Adam<double>;
template class Sgd<float>;
template class Sgd<double>;
template double ClipGradientNorm<float>(std::span<float>, double);
template double ClipGradientNorm<double>(std::span<double>, double);

}  // namespace qpole
