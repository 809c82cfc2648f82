// nn/dense_kernel.h for any x86-64 (and any other) CPU: the same recurrence
// one element at a time, the fused multiply-add computed exactly in binary64
// (Fma32 below), inline, instead of calling std::fma (glibc's fmaf is exact
// too, but a call per element, and on CPUs without FMA its software path is
// about 10x slower still). Compiled with the project's baseline flags. Where
// the target itself has FMA (aarch64), std::fma is one instruction and is
// used instead.
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "nn/dense_kernel.h"

namespace qpole::internal {

// fma(a, b, c) for binary32, rounded once, from binary64 operations:
// a * b is exact in binary64 (24 + 24 < 53 bits); s + e = a * b + c exactly
// (Knuth's TwoSum); s rounded to odd (if inexact and s's last bit is even,
// step one ulp towards e) then rounded to nearest binary32 gives the
// correctly rounded result, since 53 >= 2 * 24 + 2 (Boldo & Melquiond 2008,
// "Emulation of FMA and correctly rounded sums: proved algorithms using
// rounding to odd"). Under the caller's MXCSR the conversions treat
// denormal inputs (DAZ) and tiny results (FTZ) as the FMA instruction does.
// NaN payloads may differ from the hardware's (a NaN stays a NaN).
inline float Fma32(float a, float b, float c) {
  const double p = static_cast<double>(a) * static_cast<double>(b);
  const double cd = c;
  const double s = p + cd;
  const double bv = s - p;
  const double e = (p - (s - bv)) + (cd - bv);
  const uint64_t bits = std::bit_cast<uint64_t>(s);
  const bool finite = (bits & 0x7FF0000000000000ull) != 0x7FF0000000000000ull;
  // Branch-free (the condition is unpredictable): s != 0 whenever e != 0
  // (s == 0 only for an exact sum). Towards e: away from zero when e has
  // s's sign, else towards zero.
  const uint64_t step = static_cast<uint64_t>(e != 0.0) & ~bits & 1u &
                        static_cast<uint64_t>(finite);
  const uint64_t towards_zero = static_cast<uint64_t>((e > 0.0) != (s > 0.0));
  const uint64_t adjusted = bits + step - 2 * (step & towards_zero);
  return static_cast<float>(std::bit_cast<double>(adjusted));
}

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
#if defined(QPOLE_NN_UNFUSED)  // measurement only (CMake QPOLE_NN_UNFUSED)
        for (int i = 0; i < rows; ++i) acc[i] = lp[i] * x + acc[i];
#elif defined(QPOLE_NN_LIBM_FMA) || defined(__ARM_FEATURE_FMA) || defined(__FMA__)
        // glibc's fmaf (measurement only, QPOLE_NN_LIBM_FMA), or where the
        // target has a fused multiply-add instruction (aarch64; x86 built
        // with QPOLE_NATIVE), that instruction: exact, so the same bits as
        // Fma32.
        for (int i = 0; i < rows; ++i) acc[i] = std::fma(lp[i], x, acc[i]);
#else
        for (int i = 0; i < rows; ++i) acc[i] = Fma32(lp[i], x, acc[i]);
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
