#include "nn/categorical.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/portable_math.h"

namespace qpole {

template <typename Scalar>
void ProjectDistribution(const CategoricalSupport& support, Scalar reward,
                         Scalar discount, const Scalar* probs, Scalar* m) {
  const int n = support.num_atoms;
  QPOLE_CHECK(n >= 2 && support.v_min < support.v_max);
  QPOLE_CHECK(discount >= Scalar(0));
  const Scalar v_min = static_cast<Scalar>(support.v_min);
  const Scalar v_max = static_cast<Scalar>(support.v_max);
  const Scalar dz = static_cast<Scalar>(support.delta());
  for (int j = 0; j < n; ++j) m[j] = Scalar(0);
  for (int j = 0; j < n; ++j) {
    const Scalar z = static_cast<Scalar>(support.atom(j));
    const Scalar tz = std::clamp(reward + discount * z, v_min, v_max);
    // Rounding may put b a hair past the last atom: clamp it.
    const Scalar b = std::min((tz - v_min) / dz, static_cast<Scalar>(n - 1));
    const Scalar lf = std::floor(b), uf = std::ceil(b);
    const int l = static_cast<int>(lf), u = static_cast<int>(uf);
    if (l == u) {
      m[l] += probs[j];  // b on an atom: (u - b) + (b - l) would give it 0
    } else {
      m[l] += probs[j] * (uf - b);
      m[u] += probs[j] * (b - lf);
    }
  }
}

template <typename Scalar>
void Softmax(const Scalar* x, int n, Scalar* p) {
  Scalar mx = x[0];
  for (int j = 1; j < n; ++j) mx = std::max(mx, x[j]);
  Scalar sum = 0;
  for (int j = 0; j < n; ++j) {
    p[j] = Exp(x[j] - mx);
    sum += p[j];
  }
  const Scalar inv = Scalar(1) / sum;
  for (int j = 0; j < n; ++j) p[j] *= inv;
}

template <typename Scalar>
void LogSoftmax(const Scalar* x, int n, Scalar* out) {
  Scalar mx = x[0];
  for (int j = 1; j < n; ++j) mx = std::max(mx, x[j]);
  Scalar sum = 0;
  for (int j = 0; j < n; ++j) sum += Exp(x[j] - mx);
  const Scalar lse = mx + Log(sum);
  for (int j = 0; j < n; ++j) out[j] = x[j] - lse;
}

template <typename Scalar>
double CategoricalCrossEntropy(const Scalar* logits, const Scalar* m, int n,
                               Scalar scale, Scalar* grad) {
  QPOLE_CHECK(n >= 1);
  Scalar mx = logits[0];
  for (int j = 1; j < n; ++j) mx = std::max(mx, logits[j]);
  Scalar sum = 0;
  for (int j = 0; j < n; ++j) {
    grad[j] = Exp(logits[j] - mx);  // unnormalised p_j, for now
    sum += grad[j];
  }
  const Scalar lse = mx + Log(sum);
  const Scalar inv = Scalar(1) / sum;
  double loss = 0;
  for (int j = 0; j < n; ++j) {
    loss -= static_cast<double>(m[j]) * static_cast<double>(logits[j] - lse);
    grad[j] = scale * (grad[j] * inv - m[j]);
  }
  return loss;
}

template <typename Scalar>
Scalar ExpectedValue(const CategoricalSupport& support, const Scalar* probs) {
  Scalar q = 0;
  for (int j = 0; j < support.num_atoms; ++j) {
    q += probs[j] * static_cast<Scalar>(support.atom(j));
  }
  return q;
}

#define QPOLE_CATEGORICAL(S)                                                   \
  template void ProjectDistribution<S>(const CategoricalSupport&, S, S,        \
                                       const S*, S*);                          \
  template void Softmax<S>(const S*, int, S*);                                 \
  template void LogSoftmax<S>(const S*, int, S*);                              \
  template double CategoricalCrossEntropy<S>(const S*, const S*, int, S, S*);  \
  template S ExpectedValue<S>(const CategoricalSupport&, const S*);
QPOLE_CATEGORICAL(float)
QPOLE_CATEGORICAL(double)
#undef QPOLE_CATEGORICAL

}  // namespace qpole
