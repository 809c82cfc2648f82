// qpole::Exp over an array, vectorised across elements: out[j] = Exp(x[j])
// (core/portable_math.h, the float overload), the same bits as the scalar
// call for every input, NaN, infinities and subnormal results included.
// Each element is computed on its own (no reduction); elements in the
// common range take a branch-free path that runs in vector lanes
// (nn/kernels/exp_array_*.cc, one per instruction set, chosen like the
// network kernel by nn/kernel.h's ActiveNnKernel) and that leaves to the
// scalar Exp the few elements whose rounding it cannot be sure of
// (kernels/exp_array_body.h). Checked bit for bit against Exp in
// exp_array_test.cc, and on all 2^32 floats by exp_array_exhaustive.cc.
#ifndef QPOLE_NN_EXP_ARRAY_H_
#define QPOLE_NN_EXP_ARRAY_H_

#include <cstddef>

namespace qpole {

// out[j] = Exp(x[j]) for 0 <= j < n. x and out may be the same array (in
// place); otherwise they must not overlap. REQUIRES: n >= 0.
void ExpArray(const float* x, std::ptrdiff_t n, float* out);

namespace internal {
// The implementations, one per kernel (nn/kernel.h).
void ExpArrayGeneric(const float* x, std::ptrdiff_t n, float* out);
void ExpArrayAvx2(const float* x, std::ptrdiff_t n, float* out);
void ExpArrayAvx512(const float* x, std::ptrdiff_t n, float* out);
}  // namespace internal

}  // namespace qpole

#endif  // QPOLE_NN_EXP_ARRAY_H_
