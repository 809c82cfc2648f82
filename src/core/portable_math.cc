#include "core/portable_math.h"

#include <bit>
#include <cstdint>
#include <limits>

#include "core/portable_math_inl.h"

namespace qpole {
namespace {

// 2^k as a double, for -1022 <= k <= 1023.
double TwoTo(int k) {
  return std::bit_cast<double>(static_cast<uint64_t>(k + 1023) << 52);
}

}  // namespace

double Exp(double x) {
  if (x != x) return x + x;  // NaN
  if (x > 709.782712893383973096) return std::numeric_limits<double>::infinity();
  if (x < -745.133219101941108420) return 0.0;
  double kd = 0;
  const double y = internal::ExpReduced(x, &kd);
  const int k = static_cast<int>(kd);
  if (k > 1023) return (y * 2.0) * TwoTo(k - 1);
  if (k >= -1022) return y * TwoTo(k);
  return (y * TwoTo(k + 1000)) * TwoTo(-1000);  // subnormal result
}

double Log(double x) {
  using internal::kLn2Hi;
  using internal::kLn2Lo;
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
