// The body of nn/exp_array.h's ExpArray, included by one translation unit
// per instruction set (exp_array_generic.cc, exp_array_avx2.cc,
// exp_array_avx512.cc), which the compiler vectorises with that set's
// lanes. Every element goes through the same IEEE-754 operations in the
// same order whatever the lane count (-ffp-contract=off keeps them
// unfused), and every result equals the scalar qpole::Exp's (see
// exp_float below for why). Static and always inlined: each
// translation unit keeps its own copy, compiled for its instruction set
// (an inline function shared between them would be merged by the linker).
#ifndef QPOLE_NN_KERNELS_EXP_ARRAY_BODY_H_
#define QPOLE_NN_KERNELS_EXP_ARRAY_BODY_H_

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>

#include "core/portable_math.h"
#include "core/portable_math_inl.h"

namespace qpole::internal {

// The float Exp(x) is the double Exp(x) rounded once to float. The vector
// path gets that float without the double Exp's degree-13 polynomial: it
// computes e^x in double with an error far below a float's half-ulp (a
// table of 2^(i/32) and a degree-5 polynomial; about 23 % faster on 8
// samples' 51 atoms, nn_bench ExpArray), and its rounding to float
// is then the rounding of the exact e^x, and so of the double Exp, unless
// e^x lies near a float rounding boundary (the midpoint of two floats).
// Those elements (about 1 in 65,000), and those outside [kMin, kMax] (where
// a result could be a subnormal or infinite float) or NaN, take the scalar
// Exp. Checked against it bit for bit on all 2^32 floats
// (src/nn/exp_array_exhaustive.cc, run by hand) and in exp_array_test.cc.
namespace exp_float {

constexpr double kMin = -87.0, kMax = 88.0;  // e^x a normal float
constexpr int kTableBits = 5;
constexpr int kTableSize = 1 << kTableBits;

// 2^(i/32) for i < 32, to about an ulp of double: the Taylor series of
// e^u, u = i ln 2 / 32 < 0.68, to 30 terms (remainder < 1e-40), evaluated
// by the compiler.
constexpr double TwoToFraction(int i) {
  const double u = i * (6.93147180559945309417e-01 / kTableSize);
  double term = 1.0, sum = 1.0;
  for (int n = 1; n <= 30; ++n) {
    term = term * u / n;
    sum += term;
  }
  return sum;
}

struct Table {
  double v[kTableSize] = {};
  constexpr Table() {
    for (int i = 0; i < kTableSize; ++i) v[i] = TwoToFraction(i);
  }
};
inline constexpr Table kTwoToFraction;

// How close, in units of the double's last place, the double e^x may come
// to a float midpoint and still be rounded by the vector path. The two
// doubles, the vector path's and the double Exp's, differ by at most 21
// ulps on the 3.6 x 10^7 inputs of exp_array_test (the polynomial's
// remainder r^6 / 6! < 2.2e-15 for |r| <= ln 2 / 64 is about 10 ulps; the
// table's and the operations' roundings add a few); the test allows 64.
// 2^12 ulps is 64 times that and sends at most 2 * 2^12 / 2^29 of the
// inputs, about 1 in 65,000, to the scalar Exp.
constexpr int64_t kMidpointMargin = int64_t{1} << 12;

// e^x in double, for kMin <= x <= kMax, and whether its rounding to float
// is in doubt (*near: within kMidpointMargin ulps of a float midpoint). No
// branches. e^x = 2^e 2^(i/32) e^r, x = (32 e + i) ln 2 / 32 + r.
[[gnu::always_inline]] static inline double Exp(double x, bool* near) {
  constexpr double kInvStep = kTableSize * kInvLn2;   // exact: a power of 2
  constexpr double kStepHi = kLn2Hi / kTableSize;     // exact: a power of 2
  constexpr double kStepLo = kLn2Lo / kTableSize;
  const double t = x * kInvStep + kRoundShift;
  const double kd = t - kRoundShift;  // round(x * 32 / ln 2), |kd| < 4100
  const int64_t k = static_cast<int64_t>(std::bit_cast<uint64_t>(t) -
                                         std::bit_cast<uint64_t>(kRoundShift));
  const double hi = x - kd * kStepHi;  // exact (kStepHi has 32 bits, kd 13)
  const double r = hi - kd * kStepLo;  // |r| <= ln 2 / 64 + 2^-40
  constexpr double c2 = 1.0 / 2, c3 = 1.0 / 6, c4 = 1.0 / 24, c5 = 1.0 / 120;
  const double q = c2 + r * (c3 + r * (c4 + r * c5));
  const double em1 = r + r * r * q;                  // e^r - 1
  const double f = kTwoToFraction.v[k & (kTableSize - 1)];
  const double y = (f + f * em1) *
                   std::bit_cast<double>(static_cast<uint64_t>((k >> kTableBits) + 1023) << 52);
  // A float's 24 significant bits are the double's top 24; the 29 below
  // them give the position between two floats, 2^28 the midpoint.
  const int64_t below = static_cast<int64_t>(std::bit_cast<uint64_t>(y) & 0x1FFFFFFFu);
  const int64_t d = below - (int64_t{1} << 28);
  *near = d < kMidpointMargin && d > -kMidpointMargin;
  return y;
}

}  // namespace exp_float

// Whether exp_float::Exp's rounding of e^v is in doubt (near) or v is
// outside its range (or NaN): then the scalar Exp decides.
[[gnu::always_inline]] static inline int InDoubt(double v, bool near) {
  // | rather than ||: no branch, so that the loop runs in vector lanes.
  return static_cast<int>(near) | static_cast<int>(!(v >= exp_float::kMin)) |
         static_cast<int>(!(v <= exp_float::kMax));
}

// Blocks of kExpBlock elements: the branch-free path on all of them, with a
// flag for any element in doubt, then, only when the flag is set, the
// scalar Exp for those elements; then the store (so that x may be out).
template <int kBlock>
[[gnu::always_inline]] static inline void ExpBlock(const float* x, int m, float* out) {
  float res[kBlock];
  int any = 0;
  for (int j = 0; j < m; ++j) {
    const double v = static_cast<double>(x[j]);
    bool near = false;
    res[j] = static_cast<float>(exp_float::Exp(v, &near));
    any |= InDoubt(v, near);
  }
  if (any) {  // rare: find the elements again
    for (int j = 0; j < m; ++j) {
      const double v = static_cast<double>(x[j]);
      bool near = false;
      exp_float::Exp(v, &near);
      if (InDoubt(v, near)) res[j] = qpole::Exp(x[j]);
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
