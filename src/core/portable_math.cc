#include "core/portable_math.h"

#include <algorithm>
#include <bit>
#include <cstddef>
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
  if (x != x) return x + x;                  // NaN
  if (x < 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return -std::numeric_limits<double>::infinity();
  if (x == std::numeric_limits<double>::infinity()) return x;
  if ((std::bit_cast<uint64_t>(x) >> 52) == 0) {  // subnormal: scale into the normal range
    return internal::LogNormal(x * 18014398509481984.0, -54);  // 2^54
  }
  return internal::LogNormal(x, 0);
}

void PowArray(const double* x, double y, std::ptrdiff_t n, double* out) {
  constexpr std::ptrdiff_t kBlock = 16;
  for (std::ptrdiff_t k0 = 0; k0 < n; k0 += kBlock) {
    const std::ptrdiff_t m = std::min(kBlock, n - k0);
    double res[kBlock];
    int outside = 0;
    for (std::ptrdiff_t j = 0; j < m; ++j) {
      const double v = x[k0 + j];
      // Log's branch for a positive, normal, finite x, and Exp's for an
      // argument in its fast range: the same operations as Pow's.
      const double t = y * internal::LogNormal(v, 0);
      res[j] = internal::ExpFastRange(t);
      const uint64_t e = std::bit_cast<uint64_t>(v) >> 52;  // sign and exponent
      outside |= static_cast<int>(e == 0 || e >= 0x7FF) |
                 static_cast<int>(!(t >= internal::kExpFastMin)) |
                 static_cast<int>(!(t <= internal::kExpFastMax));
    }
    if (outside) {  // rare: redo the block one by one
      for (std::ptrdiff_t j = 0; j < m; ++j) res[j] = Pow(x[k0 + j], y);
    }
    for (std::ptrdiff_t j = 0; j < m; ++j) out[k0 + j] = res[j];
  }
}

}  // namespace qpole
