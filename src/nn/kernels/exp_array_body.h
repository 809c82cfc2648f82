// The body of nn/exp_array.h's ExpArray, included by one translation unit
// per instruction set (exp_array_generic.cc, exp_array_avx2.cc,
// exp_array_avx512.cc), which the compiler vectorises with that set's
// lanes. Every element goes through the operations of qpole::Exp in their
// order (core/portable_math_inl.h; -ffp-contract=off keeps them unfused),
// so the lane count changes no bit. Static and always inlined: each
// translation unit keeps its own copy, compiled for its instruction set
// (an inline function shared between them would be merged by the linker).
#ifndef QPOLE_NN_KERNELS_EXP_ARRAY_BODY_H_
#define QPOLE_NN_KERNELS_EXP_ARRAY_BODY_H_

#include <algorithm>
#include <cstddef>

#include "core/portable_math.h"
#include "core/portable_math_inl.h"

namespace qpole::internal {

// Blocks of kExpBlock elements: the branch-free path on all of them, with a
// flag for any element outside its range (or NaN), then, only when the flag
// is set, the scalar Exp for those elements; then the store (so that x may
// be out).
template <int kBlock>
[[gnu::always_inline]] static inline void ExpBlock(const float* x, int m, float* out) {
  float res[kBlock];
  int outside = 0;
  for (int j = 0; j < m; ++j) {
    const double v = static_cast<double>(x[j]);
    res[j] = static_cast<float>(ExpFastRange(v));
    // & rather than &&: no branch, so that the loop runs in vector lanes.
    outside |= static_cast<int>(!(v >= kExpFastMin)) | static_cast<int>(!(v <= kExpFastMax));
  }
  if (outside) {
    for (int j = 0; j < m; ++j) {
      const double v = static_cast<double>(x[j]);
      if (!(v >= kExpFastMin && v <= kExpFastMax)) res[j] = static_cast<float>(Exp(v));
    }
  }
  for (int j = 0; j < m; ++j) out[j] = res[j];
}

[[gnu::always_inline]] static inline void ExpArrayBody(const float* x, std::ptrdiff_t n,
                                                       float* out) {
  constexpr int kExpBlock = 32;
  std::ptrdiff_t j0 = 0;
  for (; j0 + kExpBlock <= n; j0 += kExpBlock) ExpBlock<kExpBlock>(x + j0, kExpBlock, out + j0);
  if (j0 < n) ExpBlock<kExpBlock>(x + j0, static_cast<int>(n - j0), out + j0);
}

}  // namespace qpole::internal

#endif  // QPOLE_NN_KERNELS_EXP_ARRAY_BODY_H_
