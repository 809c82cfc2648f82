// nn/dense_kernel.h for any x86-64 (and any other) CPU: the same recurrence
// one element at a time, the fused multiply-add by std::fma (exact: one
// rounding, whether the CPU has an FMA instruction or glibc emulates it).
// Compiled with the project's baseline flags.
#include <cmath>
#include <cstddef>

#include "nn/dense_kernel.h"

namespace qpole::internal {

void GemmGeneric(const GemmArgs& a) {
  constexpr int kBlock = 64;  // rows accumulated together (stack buffer)
  float acc[kBlock];
  for (int j = 0; j < a.n; ++j) {
    const float* rcol = a.r + j * a.rn;
    float* ccol = a.c + j * a.ldc;
    for (int i0 = 0; i0 < a.m; i0 += kBlock) {
      const int rows = a.m - i0 < kBlock ? a.m - i0 : kBlock;
      for (int i = 0; i < rows; ++i) acc[i] = a.bias ? a.bias[i0 + i] : 0.0f;
      const float* lp = a.l + i0;
      for (int k = 0; k < a.p; ++k) {
        const float x = rcol[k * a.rk];
#ifdef QPOLE_NN_UNFUSED  // measurement only (CMake QPOLE_NN_UNFUSED)
        for (int i = 0; i < rows; ++i) acc[i] = lp[i] * x + acc[i];
#else
        for (int i = 0; i < rows; ++i) acc[i] = std::fma(lp[i], x, acc[i]);
#endif
        lp += a.ldl;
      }
      for (int i = 0; i < rows; ++i) {
        float v = acc[i];
        if (a.epilogue == Epilogue::kRelu) {
          v = 0.0f > v ? 0.0f : v;  // maxps(0, v): v when v is NaN
        } else if (a.epilogue == Epilogue::kReluMask) {
          v = a.mask[i0 + i + j * a.ldm] > 0.0f ? v : 0.0f;
        }
        if (a.accumulate) v = ccol[i0 + i] + v;
        ccol[i0 + i] = v;
      }
    }
  }
}

void TransposeGeneric(const float* a, int rows, int cols, float* t) {
  constexpr int kBlock = 16;
  for (int j0 = 0; j0 < cols; j0 += kBlock) {
    const int j1 = j0 + kBlock < cols ? j0 + kBlock : cols;
    for (int i0 = 0; i0 < rows; i0 += kBlock) {
      const int i1 = i0 + kBlock < rows ? i0 + kBlock : rows;
      for (int j = j0; j < j1; ++j) {
        for (int i = i0; i < i1; ++i) {
          t[j + static_cast<std::ptrdiff_t>(i) * cols] =
              a[i + static_cast<std::ptrdiff_t>(j) * rows];
        }
      }
    }
  }
}

}  // namespace qpole::internal
