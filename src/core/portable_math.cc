#include "core/portable_math.h"

#include <bit>
#include <cstdint>
#include <limits>

namespace qpole {
namespace {

// ln 2 split so that k * kLn2Hi is exact for |k| < 2^11: kLn2Hi keeps the
// top 32 significant bits of ln 2, kLn2Lo is the rest, rounded.
constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 0x3FE62E42FEE00000
constexpr double kLn2Lo = 1.90821492927058770002e-10;  // ln 2 - kLn2Hi
constexpr double kInvLn2 = 1.44269504088896338700e+00;
constexpr double kRoundShift = 6755399441055744.0;     // 1.5 * 2^52

// 2^k as a double, for -1022 <= k <= 1023.
double TwoTo(int k) {
  return std::bit_cast<double>(static_cast<uint64_t>(k + 1023) << 52);
}

}  // namespace

double Exp(double x) {
  if (x != x) return x + x;  // NaN
  if (x > 709.782712893383973096) return std::numeric_limits<double>::infinity();
  if (x < -745.133219101941108420) return 0.0;
  // x = k ln2 + r, |r| <= ln2 / 2 (plus rounding): k = round(x / ln 2), by
  // the add-and-subtract trick (round to nearest even, exact).
  const double kd = (x * kInvLn2 + kRoundShift) - kRoundShift;
  const int k = static_cast<int>(kd);
  const double hi = x - kd * kLn2Hi;  // exact (Sterbenz / exact product)
  const double lo = kd * kLn2Lo;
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
  const double y = 1.0 + em1;
  if (k > 1023) return (y * 2.0) * TwoTo(k - 1);
  if (k >= -1022) return y * TwoTo(k);
  return (y * TwoTo(k + 1000)) * TwoTo(-1000);  // subnormal result
}

double Log(double x) {
  if (x != x) return x + x;                  // NaN
  if (x < 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return -std::numeric_limits<double>::infinity();
  if (x == std::numeric_limits<double>::infinity()) return x;
  uint64_t bits = std::bit_cast<uint64_t>(x);
  int e = 0;
  if ((bits >> 52) == 0) {  // subnormal: scale into the normal range
    bits = std::bit_cast<uint64_t>(x * 18014398509481984.0);  // 2^54
    e = -54;
  }
  e += static_cast<int>(bits >> 52) - 1023;
  // m in [sqrt(2)/2, sqrt(2)): take the mantissa with exponent 0, and halve
  // it (e + 1) when it is at or above sqrt(2) (0x6A09E in the top bits).
  uint64_t mant = bits & 0x000FFFFFFFFFFFFFull;
  if (mant >= 0x6A09E667F3BCDull) {
    mant |= 0x3FE0000000000000ull;  // m / 2
    ++e;
  } else {
    mant |= 0x3FF0000000000000ull;
  }
  const double m = std::bit_cast<double>(mant);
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

}  // namespace qpole
