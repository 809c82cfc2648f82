// The float kernel of Mlp: one register-blocked matrix product with the
// bias, ReLU, ReLU-mask and accumulate steps fused into it, so that a dense
// layer's forward pass, its weight gradient and the backpropagated delta are
// each one pass over memory. Internal to nn/ (mlp.cc and layers built on
// it); the implementations live in nn/kernels/, one translation unit per
// instruction set, and nn/kernel.h picks one at run time.
//
// Determinism (the contract every implementation keeps). Every output
// element is computed by the same sequence of IEEE-754 binary32 operations,
// whatever the instruction set, vector width, matrix shapes, tiling, the
// element's position in a tile or the alignment of any buffer:
//   acc = bias ? bias[i] : +0
//   for k = 0 .. p-1:  acc = fma(L(i, k), R(k, j), acc)   (fused: one rounding)
//   kRelu:      acc = (0 > acc) ? +0 : acc               (maxps(0, acc))
//   kReluMask:  acc = (mask(i, j) > 0) ? acc : +0        (ordered compare)
//   accumulate: acc = C(i, j) + acc
// then the store. Vectors run across independent rows i, never across k.
// Row tails use masked loads and stores (lanes past the end compute on
// zeros and are never written). Every kernel runs under the caller's MXCSR
// (Mlp sets flush-to-zero and denormals-are-zero around its calls, see
// nn/flush_denormals.h), which vector and scalar SSE/AVX arithmetic and
// glibc's fmaf all obey, so subnormals are handled identically too. The
// generic kernel computes the fma with std::fma (exact on every CPU).
#ifndef QPOLE_NN_DENSE_KERNEL_H_
#define QPOLE_NN_DENSE_KERNEL_H_

#include <cstddef>

namespace qpole::internal {

// What happens to acc after the product.
enum class Epilogue {
  kNone,
  kRelu,      // max(acc, 0), NaN propagated (as std::max(acc, 0))
  kReluMask,  // mask(i, j) > 0 ? acc : 0 (ReLU'(z) from a = max(z, 0))
};

// C(i, j) (i < m, j < n) from the recurrence above, with
//   L(i, k) = l[i + k * ldl]        (columns of L contiguous)
//   R(k, j) = r[k * rk + j * rn]    (any strides: read by broadcast)
//   C(i, j) = c[i + j * ldc],  mask(i, j) = mask[i + j * ldm]
// stored as C = acc, or C = C + acc when accumulate. bias may be null (0).
// REQUIRES: m, n >= 1, p >= 0; C overlaps none of the inputs.
struct GemmArgs {
  int m = 0, n = 0, p = 0;
  const float* l = nullptr;
  std::ptrdiff_t ldl = 0;
  const float* r = nullptr;
  std::ptrdiff_t rk = 0, rn = 0;
  float* c = nullptr;
  std::ptrdiff_t ldc = 0;
  const float* bias = nullptr;
  Epilogue epilogue = Epilogue::kNone;
  const float* mask = nullptr;
  std::ptrdiff_t ldm = 0;
  bool accumulate = false;
};

// The product above on the kernel in use (nn/kernel.h: ActiveNnKernel).
void Gemm(const GemmArgs& a);

// t (cols x rows, column-major) = transpose of a (rows x cols,
// column-major); exact (a copy), on the kernel in use.
void Transpose(const float* a, int rows, int cols, float* t);

// One implementation per instruction set (nn/kernels/gemm_*.cc). Call the
// AVX ones only where the CPU supports them (nn/kernel.h).
void GemmGeneric(const GemmArgs& a);
void GemmAvx2(const GemmArgs& a);
void GemmAvx512(const GemmArgs& a);
void TransposeGeneric(const float* a, int rows, int cols, float* t);
void TransposeAvx2(const float* a, int rows, int cols, float* t);
void TransposeAvx512(const float* a, int rows, int cols, float* t);

}  // namespace qpole::internal

#endif  // QPOLE_NN_DENSE_KERNEL_H_
