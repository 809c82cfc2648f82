#include "nn/categorical.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/portable_math.h"
#include "nn/exp_array.h"

namespace qpole {

namespace {

// Most atoms a support may have for the stack buffers below (larger ones
// take the heap).
constexpr int kStackAtoms = 256;

// z_j = static_cast<Scalar>(support.atom(j)), j < n, with delta() computed
// once (the same double value atom() computes each time).
template <typename Scalar>
void Atoms(const CategoricalSupport& support, Scalar* z) {
  const double v_min = support.v_min, dz = support.delta();
  for (int j = 0; j < support.num_atoms; ++j) z[j] = static_cast<Scalar>(v_min + j * dz);
}

}  // namespace

namespace {

// T z_j's position b_j on the support and l_j = floor(b_j), computed as a
// truncation (b_j >= 0: T z_j >= v_min), independently per atom
// (vectorisable).
template <typename Scalar>
void ProjectedPositions(const CategoricalSupport& support, const Scalar* z, Scalar reward,
                        Scalar discount, Scalar* bj, Scalar* lj) {
  const int n = support.num_atoms;
  QPOLE_CHECK(n >= 2 && support.v_min < support.v_max);
  QPOLE_CHECK(discount >= Scalar(0));
  const Scalar v_min = static_cast<Scalar>(support.v_min);
  const Scalar v_max = static_cast<Scalar>(support.v_max);
  const Scalar dz = static_cast<Scalar>(support.delta());
  for (int j = 0; j < n; ++j) {
    const Scalar tz = std::clamp(reward + discount * z[j], v_min, v_max);
    // Rounding may put b a hair past the last atom: clamp it.
    const Scalar b = std::min((tz - v_min) / dz, static_cast<Scalar>(n - 1));
    bj[j] = b;
    lj[j] = static_cast<Scalar>(static_cast<int>(b));
  }
}

// Atom j's mass added to m, as in ProjectDistribution.
template <typename Scalar>
inline void AddMass(Scalar p, Scalar b, Scalar lf, Scalar* m) {
  const int l = static_cast<int>(lf);
  if (lf == b) {
    m[l] += p;  // b on an atom: (u - b) + (b - l) would give it 0
  } else {
    const Scalar uf = lf + Scalar(1);  // ceil(b)
    m[l] += p * (uf - b);
    m[l + 1] += p * (b - lf);
  }
}

}  // namespace

template <typename Scalar>
void ProjectDistribution(const CategoricalSupport& support, Scalar reward,
                         Scalar discount, const Scalar* probs, Scalar* m) {
  const Scalar* p[1] = {probs};
  ProjectDistributions(support, 1, &reward, &discount, p, m, support.num_atoms);
}

template <typename Scalar>
void ProjectDistributions(const CategoricalSupport& support, std::ptrdiff_t count,
                          const Scalar* rewards, const Scalar* discounts,
                          const Scalar* const* probs, Scalar* m, std::ptrdiff_t ldm) {
  constexpr int kSide = 4;  // samples projected side by side
  const int n = support.num_atoms;
  const size_t per = static_cast<size_t>(n) * (1 + 2 * kSide);
  Scalar stack[kStackAtoms * (1 + 2 * kSide)];
  std::vector<Scalar> heap;
  Scalar* z = stack;
  if (n > kStackAtoms) {
    heap.resize(per);
    z = heap.data();
  }
  Atoms(support, z);
  Scalar* bj = z + n;             // kSide blocks of n
  Scalar* lj = bj + kSide * n;    // kSide blocks of n
  for (std::ptrdiff_t c0 = 0; c0 < count; c0 += kSide) {
    const int g = static_cast<int>(std::min<std::ptrdiff_t>(kSide, count - c0));
    for (int c = 0; c < g; ++c) {
      ProjectedPositions(support, z, rewards[c0 + c], discounts[c0 + c], bj + c * n,
                         lj + c * n);
      Scalar* mc = m + (c0 + c) * ldm;
      for (int j = 0; j < n; ++j) mc[j] = Scalar(0);
    }
    // The masses, each sample's in atom order; the samples interleaved
    // (independent targets), so that one's chain of additions hides
    // another's latency.
    for (int j = 0; j < n; ++j) {
      for (int c = 0; c < g; ++c) {
        AddMass(probs[c0 + c][j], bj[c * n + j], lj[c * n + j], m + (c0 + c) * ldm);
      }
    }
  }
}

namespace {

// x = Exp(x) elementwise: in vector lanes for float (nn/exp_array.h, the
// same bits as the scalar loop), one at a time for double.
template <typename Scalar>
void ExpInPlace(Scalar* x, std::ptrdiff_t n) {
  if constexpr (std::is_same_v<Scalar, float>) {
    ExpArray(x, n, x);
  } else {
    for (std::ptrdiff_t j = 0; j < n; ++j) x[j] = Exp(x[j]);
  }
}

// out[j] = Exp(x[j] - mx), j < n. out may be x.
template <typename Scalar>
void ExpShifted(const Scalar* x, int n, Scalar mx, Scalar* out) {
  for (int j = 0; j < n; ++j) out[j] = x[j] - mx;
  ExpInPlace(out, n);
}

}  // namespace

template <typename Scalar>
void Softmax(const Scalar* x, int n, Scalar* p) {
  Scalar mx = x[0];
  for (int j = 1; j < n; ++j) mx = std::max(mx, x[j]);
  ExpShifted(x, n, mx, p);
  Scalar sum = 0;
  for (int j = 0; j < n; ++j) sum += p[j];
  const Scalar inv = Scalar(1) / sum;
  for (int j = 0; j < n; ++j) p[j] *= inv;
}

namespace {

// Blocks handled side by side: their sums are independent, so interleaving
// them hides the latency of each block's sequential chain of additions
// without changing any block's order.
constexpr std::ptrdiff_t kGroup = 8;

// f(std::integral_constant<std::ptrdiff_t, kGroup>()) when g == kGroup, the
// usual case, so that f's loops over the group have a constant count and
// keep their kGroup accumulators in registers; f(g) otherwise.
template <typename F>
void WithGroup(std::ptrdiff_t g, F&& f) {
  if (g == kGroup) {
    f(std::integral_constant<std::ptrdiff_t, kGroup>());
  } else {
    f(g);
  }
}

// For each of g consecutive blocks of n values of x (g <= kGroup): its max
// in index order to mx[c], and out = x - mx[c] (out may be x).
template <typename Scalar>
void ShiftByMax(const Scalar* x, int n, std::ptrdiff_t g, Scalar* mx, Scalar* out) {
  WithGroup(g, [&](auto gc) {
    Scalar m[kGroup];
    for (std::ptrdiff_t c = 0; c < gc; ++c) m[c] = x[c * n];
    for (int j = 1; j < n; ++j) {
      for (std::ptrdiff_t c = 0; c < gc; ++c) m[c] = std::max(m[c], x[c * n + j]);
    }
    for (std::ptrdiff_t c = 0; c < gc; ++c) mx[c] = m[c];
  });
  for (std::ptrdiff_t c = 0; c < g; ++c) {
    for (int j = 0; j < n; ++j) out[c * n + j] = x[c * n + j] - mx[c];
  }
}

// sum[c] = the sum of block c of g consecutive blocks of n values of x,
// in index order (g <= kGroup).
template <typename Scalar>
void SumBlocks(const Scalar* x, int n, std::ptrdiff_t g, Scalar* sum) {
  WithGroup(g, [&](auto gc) {
    Scalar s[kGroup] = {};
    for (int j = 0; j < n; ++j) {
      for (std::ptrdiff_t c = 0; c < gc; ++c) s[c] += x[c * n + j];
    }
    for (std::ptrdiff_t c = 0; c < gc; ++c) sum[c] = s[c];
  });
}

}  // namespace

template <typename Scalar>
void SoftmaxBlocks(Scalar* x, int n, std::ptrdiff_t count) {
  // Shift every block by its max, one Exp pass over all of them, then each
  // block's sum in order: Softmax's operations, block by block.
  for (std::ptrdiff_t c0 = 0; c0 < count; c0 += kGroup) {
    const std::ptrdiff_t g = std::min(kGroup, count - c0);
    Scalar mx[kGroup];
    ShiftByMax(x + c0 * n, n, g, mx, x + c0 * n);
  }
  ExpInPlace(x, n * count);
  for (std::ptrdiff_t c0 = 0; c0 < count; c0 += kGroup) {
    const std::ptrdiff_t g = std::min(kGroup, count - c0);
    Scalar* base = x + c0 * n;
    Scalar sum[kGroup];
    SumBlocks(base, n, g, sum);
    for (std::ptrdiff_t c = 0; c < g; ++c) {
      const Scalar inv = Scalar(1) / sum[c];
      for (int j = 0; j < n; ++j) base[c * n + j] *= inv;
    }
  }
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
  double loss = 0;
  CategoricalCrossEntropyBlocks(logits, m, n, 1, &scale, grad, &loss);
  return loss;
}

template <typename Scalar>
void CategoricalCrossEntropyBlocks(const Scalar* x, const Scalar* m, int n,
                                   std::ptrdiff_t count, const Scalar* scale, Scalar* grad,
                                   double* loss) {
  QPOLE_CHECK(n >= 1);
  // CategoricalCrossEntropy's operations, sample by sample, kGroup samples
  // side by side: their shifted logits, one Exp pass over them, then each
  // sample's sum, log-sum and loss in atom order.
  for (std::ptrdiff_t c0 = 0; c0 < count; c0 += kGroup) {
    const std::ptrdiff_t g = std::min(kGroup, count - c0);
    const Scalar* xb = x + c0 * n;
    const Scalar* mb = m + c0 * n;
    Scalar* gb = grad + c0 * n;
    Scalar mx[kGroup], sum[kGroup], lse[kGroup], inv[kGroup];
    ShiftByMax(xb, n, g, mx, gb);
    ExpInPlace(gb, n * g);  // unnormalised p, for now
    SumBlocks(gb, n, g, sum);
    for (std::ptrdiff_t c = 0; c < g; ++c) {
      lse[c] = mx[c] + Log(sum[c]);
      inv[c] = Scalar(1) / sum[c];
    }
    WithGroup(g, [&](auto gc) {
      double acc[kGroup] = {};
      for (int j = 0; j < n; ++j) {
        for (std::ptrdiff_t c = 0; c < gc; ++c) {
          acc[c] -= static_cast<double>(mb[c * n + j]) *
                    static_cast<double>(xb[c * n + j] - lse[c]);
        }
      }
      for (std::ptrdiff_t c = 0; c < gc; ++c) loss[c0 + c] = acc[c];
    });
    for (std::ptrdiff_t c = 0; c < g; ++c) {
      const Scalar sc = scale[c0 + c];
      for (int j = 0; j < n; ++j) {
        gb[c * n + j] = sc * (gb[c * n + j] * inv[c] - mb[c * n + j]);
      }
    }
  }
}

namespace {
// The atoms z_j of a support, on the stack for up to kStackAtoms of them.
template <typename Scalar>
class AtomValues {
 public:
  explicit AtomValues(const CategoricalSupport& support) {
    if (support.num_atoms > kStackAtoms) {
      heap_.resize(static_cast<size_t>(support.num_atoms));
      z_ = heap_.data();
    }
    Atoms(support, z_);
  }
  AtomValues(const AtomValues&) = delete;
  AtomValues& operator=(const AtomValues&) = delete;
  const Scalar* data() const { return z_; }

 private:
  Scalar stack_[kStackAtoms];
  std::vector<Scalar> heap_;
  Scalar* z_ = stack_;
};
}  // namespace

template <typename Scalar>
Scalar ExpectedValue(const CategoricalSupport& support, const Scalar* probs) {
  const int n = support.num_atoms;
  const AtomValues<Scalar> atoms(support);
  const Scalar* z = atoms.data();
  Scalar q = 0;
  for (int j = 0; j < n; ++j) q += probs[j] * z[j];
  return q;
}

template <typename Scalar>
void ExpectedValues(const CategoricalSupport& support, const Scalar* probs,
                    std::ptrdiff_t count, Scalar* q) {
  const int n = support.num_atoms;
  const AtomValues<Scalar> atoms(support);
  const Scalar* z = atoms.data();
  for (std::ptrdiff_t c0 = 0; c0 < count; c0 += kGroup) {
    const std::ptrdiff_t g = std::min(kGroup, count - c0);
    const Scalar* base = probs + c0 * n;
    WithGroup(g, [&](auto gc) {
      Scalar acc[kGroup] = {};
      for (int j = 0; j < n; ++j) {
        for (std::ptrdiff_t c = 0; c < gc; ++c) acc[c] += base[c * n + j] * z[j];
      }
      for (std::ptrdiff_t c = 0; c < gc; ++c) q[c0 + c] = acc[c];
    });
  }
}

#define QPOLE_CATEGORICAL(S)                                                   \
  template void ProjectDistribution<S>(const CategoricalSupport&, S, S,        \
                                       const S*, S*);                          \
  template void ProjectDistributions<S>(const CategoricalSupport&,             \
                                        std::ptrdiff_t, const S*, const S*,    \
                                        const S* const*, S*, std::ptrdiff_t);  \
  template void Softmax<S>(const S*, int, S*);                                 \
  template void SoftmaxBlocks<S>(S*, int, std::ptrdiff_t);                     \
  template void LogSoftmax<S>(const S*, int, S*);                              \
  template double CategoricalCrossEntropy<S>(const S*, const S*, int, S, S*);  \
  template void CategoricalCrossEntropyBlocks<S>(const S*, const S*, int,      \
                                                 std::ptrdiff_t, const S*, S*, \
                                                 double*);                     \
  template S ExpectedValue<S>(const CategoricalSupport&, const S*);            \
  template void ExpectedValues<S>(const CategoricalSupport&, const S*,         \
                                  std::ptrdiff_t, S*);
QPOLE_CATEGORICAL(float)
QPOLE_CATEGORICAL(double)
#undef QPOLE_CATEGORICAL

}  // namespace qpole
