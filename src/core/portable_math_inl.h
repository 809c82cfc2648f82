// Internal to qpole: the branch-free cores of qpole::Exp and qpole::Log,
// shared by the scalar functions (portable_math.cc) and the batched ones
// (nn/exp_array.h, Pcg64::FillNormal), so that both compute every result
// with the same IEEE-754 operations in the same order. Include only from
// code compiled with -ffp-contract=off (all of qpole): a fused multiply-add
// here would change bits. The functions are static (one copy per
// translation unit, always inlined): the kernels that include this are
// compiled for different instruction sets, and the linker must not pick one
// of their copies for the others.
#ifndef QPOLE_CORE_PORTABLE_MATH_INL_H_
#define QPOLE_CORE_PORTABLE_MATH_INL_H_

#include <bit>
#include <cstdint>

namespace qpole::internal {

// ln 2 split so that k * kLn2Hi is exact for |k| < 2^11: kLn2Hi keeps the
// top 32 significant bits of ln 2, kLn2Lo is the rest, rounded.
constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 0x3FE62E42FEE00000
constexpr double kLn2Lo = 1.90821492927058770002e-10;  // ln 2 - kLn2Hi
constexpr double kInvLn2 = 1.44269504088896338700e+00;
constexpr double kRoundShift = 6755399441055744.0;     // 1.5 * 2^52

// Writes k = round(x / ln 2) (to nearest even) to *kd and returns
// y = e^r, r = x - k ln 2, so that e^x = 2^k y. No branches. REQUIRES (for
// a meaningful result): |x| <= 745.2.
[[gnu::always_inline]] static inline double ExpReduced(double x, double* kd) {
  // x = k ln2 + r, |r| <= ln2 / 2 (plus rounding): k = round(x / ln 2), by
  // the add-and-subtract trick (round to nearest even, exact).
  const double t = x * kInvLn2 + kRoundShift;
  const double k = t - kRoundShift;
  *kd = k;
  const double hi = x - k * kLn2Hi;  // exact (Sterbenz / exact product)
  const double lo = k * kLn2Lo;
  const double r = hi - lo;
  // e^r - 1 = r + r^2 (1/2! + r (1/3! + ... + r 1/13!)) (Taylor; the
  // remainder r^14/14! < 5e-18 for |r| <= 0.35), by Horner.
  constexpr double c2 = 1.0 / 2, c3 = 1.0 / 6, c4 = 1.0 / 24, c5 = 1.0 / 120,
                   c6 = 1.0 / 720, c7 = 1.0 / 5040, c8 = 1.0 / 40320,
                   c9 = 1.0 / 362880, c10 = 1.0 / 3628800,
                   c11 = 1.0 / 39916800, c12 = 1.0 / 479001600,
                   c13 = 1.0 / 6227020800;
  double p = c13;
  p = c12 + r * p;
  p = c11 + r * p;
  p = c10 + r * p;
  p = c9 + r * p;
  p = c8 + r * p;
  p = c7 + r * p;
  p = c6 + r * p;
  p = c5 + r * p;
  p = c4 + r * p;
  p = c3 + r * p;
  p = c2 + r * p;
  // e^x = 2^k (1 + (hi - (lo - r^2 p))): the correction lo enters last so
  // the small terms are summed before the leading 1.
  const double em1 = hi - (lo - r * r * p);
  return 1.0 + em1;
}

// The range where Exp(x) = ExpReduced(x) * 2^k with 2^k a normal double
// (-1022 <= k <= 1023) and no special case applies: Exp's own branches
// give the same value there.
constexpr double kExpFastMin = -708.0;
constexpr double kExpFastMax = 709.0;

// Exp(x) for kExpFastMin <= x <= kExpFastMax, without branches: 2^k is
// built from the bits of x / ln 2 + 1.5 * 2^52 (its low bits hold k).
// Outside that range (or NaN) the result is meaningless, never undefined.
[[gnu::always_inline]] static inline double ExpFastRange(double x) {
  double kd;
  const double y = ExpReduced(x, &kd);
  const uint64_t k = std::bit_cast<uint64_t>(kd + kRoundShift) -
                     std::bit_cast<uint64_t>(kRoundShift);
  return y * std::bit_cast<double>((k + 1023) << 52);
}

// log(x) + extra_exponent * ln 2 for a positive, normal, finite x (the
// core of qpole::Log, which scales subnormals by 2^54 and passes -54).
// No branches (the mantissa test is a select), so that a loop over many
// inputs runs without mispredictions and may be vectorised; every result
// is the same IEEE-754 operations in the same order as Log's.
[[gnu::always_inline]] static inline double LogNormal(double x, int extra_exponent) {
  const uint64_t bits = std::bit_cast<uint64_t>(x);
  // m in [sqrt(2)/2, sqrt(2)): take the mantissa with exponent 0, and halve
  // it (e + 1) when it is at or above sqrt(2) (0x6A09E in the top bits).
  const uint64_t mant = bits & 0x000FFFFFFFFFFFFFull;
  const bool high = mant >= 0x6A09E667F3BCDull;
  const int e = extra_exponent + static_cast<int>(bits >> 52) - 1023 + (high ? 1 : 0);
  const double m =
      std::bit_cast<double>(mant | (high ? 0x3FE0000000000000ull : 0x3FF0000000000000ull));
  // log(1 + f) = f - f^2/2 + s (f^2/2 + R(s^2)), s = f / (2 + f),
  // R(z) = sum_{n >= 1} 2 z^n / (2n + 1) (the series of 2 atanh(s));
  // |s| <= 0.1716, so z <= 0.0295 and 11 terms leave < 1e-19.
  const double f = m - 1.0;
  const double s = f / (2.0 + f);
  const double z = s * s;
  constexpr double r1 = 2.0 / 3, r2 = 2.0 / 5, r3 = 2.0 / 7, r4 = 2.0 / 9,
                   r5 = 2.0 / 11, r6 = 2.0 / 13, r7 = 2.0 / 15, r8 = 2.0 / 17,
                   r9 = 2.0 / 19, r10 = 2.0 / 21, r11 = 2.0 / 23;
  double q = r11;
  q = r10 + z * q;
  q = r9 + z * q;
  q = r8 + z * q;
  q = r7 + z * q;
  q = r6 + z * q;
  q = r5 + z * q;
  q = r4 + z * q;
  q = r3 + z * q;
  q = r2 + z * q;
  q = r1 + z * q;
  const double rz = z * q;
  const double hfsq = 0.5 * f * f;
  const double ed = e;
  // e ln2 + log(m), the small terms first.
  return ed * kLn2Hi - ((hfsq - (s * (hfsq + rz) + ed * kLn2Lo)) - f);
}

}  // namespace qpole::internal

#endif  // QPOLE_CORE_PORTABLE_MATH_INL_H_
