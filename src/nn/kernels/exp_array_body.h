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

// Blocks of kExpBlock elements: the branch-free path on all of them (lanes
// past the end compute on 0), then the scalar Exp for the few outside its
// range, then the store (so that x may be out).
[[gnu::always_inline]] static inline void ExpArrayBody(const float* x, std::ptrdiff_t n, float* out) {
  constexpr int kExpBlock = 32;
  for (std::ptrdiff_t j0 = 0; j0 < n; j0 += kExpBlock) {
    const int m = static_cast<int>(std::min<std::ptrdiff_t>(kExpBlock, n - j0));
    double in[kExpBlock];
    float res[kExpBlock];
    for (int j = 0; j < kExpBlock; ++j) in[j] = j < m ? static_cast<double>(x[j0 + j]) : 0.0;
    for (int j = 0; j < kExpBlock; ++j) res[j] = static_cast<float>(ExpFastRange(in[j]));
    for (int j = 0; j < m; ++j) {
      if (!(in[j] >= kExpFastMin && in[j] <= kExpFastMax)) {
        res[j] = static_cast<float>(Exp(in[j]));
      }
    }
    for (int j = 0; j < m; ++j) out[j0 + j] = res[j];
  }
}

}  // namespace qpole::internal

#endif  // QPOLE_NN_KERNELS_EXP_ARRAY_BODY_H_
