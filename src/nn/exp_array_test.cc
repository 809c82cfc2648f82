// ExpArray against the scalar qpole::Exp, bit for bit, on every kernel this
// CPU runs: over 10^7 inputs (uniform in the softmax range and the whole
// float range, and random bit patterns: NaN, infinities, subnormals), the
// inputs whose rounding the vector path leaves to the scalar Exp, the edges
// of the vector path's range, every length of a partial block, and in
// place. (exp_array_exhaustive, run by hand, checks all 2^32 floats.)
#include "nn/exp_array.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/portable_math.h"
#include "core/random.h"
#include "nn/kernel.h"
#include "nn/kernels/exp_array_body.h"

namespace qpole {
namespace {

using ExpArrayFn = void (*)(const float*, std::ptrdiff_t, float*);

struct Impl {
  NnKernel kernel;
  ExpArrayFn fn;
};

std::vector<Impl> Supported() {
  std::vector<Impl> v = {{NnKernel::kGeneric, internal::ExpArrayGeneric}};
  if (NnKernelSupported(NnKernel::kAvx2)) v.push_back({NnKernel::kAvx2, internal::ExpArrayAvx2});
  if (NnKernelSupported(NnKernel::kAvx512)) {
    v.push_back({NnKernel::kAvx512, internal::ExpArrayAvx512});
  }
  return v;
}

// Number of j with bits(out[j]) != bits(Exp(x[j])); the first one is
// reported through *first.
int64_t Mismatches(const std::vector<float>& x, const std::vector<float>& out,
                   std::string* first) {
  int64_t bad = 0;
  for (size_t j = 0; j < x.size(); ++j) {
    const float want = Exp(x[j]);
    if (std::bit_cast<uint32_t>(want) != std::bit_cast<uint32_t>(out[j])) {
      if (bad++ == 0) {
        *first = "x = " + std::to_string(x[j]) + " (bits " +
                 std::to_string(std::bit_cast<uint32_t>(x[j])) + "): got " +
                 std::to_string(out[j]) + ", Exp gives " + std::to_string(want);
      }
    }
  }
  return bad;
}

void ExpectSameBits(const std::vector<float>& x, const char* what) {
  for (const Impl& impl : Supported()) {
    std::vector<float> out(x.size(), -1.0f);
    impl.fn(x.data(), static_cast<std::ptrdiff_t>(x.size()), out.data());
    std::string first;
    EXPECT_EQ(Mismatches(x, out, &first), 0)
        << what << " on " << NnKernelName(impl.kernel) << ": first " << first;
  }
}

TEST(ExpArray, SameBitsAsExpOnTenMillionInputs) {
  Pcg64 rng(11);
  constexpr int kPerRange = 2500000;
  std::vector<float> x;
  x.reserve(4 * kPerRange);
  for (double range : {1.0, 60.0, 800.0}) {  // softmax differences, then beyond
    for (int i = 0; i < kPerRange; ++i) x.push_back(static_cast<float>(rng.Uniform(-range, range)));
  }
  // Random bit patterns: every exponent, NaNs, infinities, subnormals.
  for (int i = 0; i < kPerRange; ++i) {
    x.push_back(std::bit_cast<float>(static_cast<uint32_t>(rng.NextUint64() >> 32)));
  }
  ASSERT_GE(x.size(), 10000000u);
  ExpectSameBits(x, "random inputs");
}

// The vector path's double e^x stays within 64 ulps of the double Exp (its
// midpoint margin, 2^12 ulps, assumes far less than that margin), and the inputs it finds too near a
// float midpoint, which take the scalar Exp, come out right too. Every
// 61st float in [-30, 30]: about 2 x 10^7 inputs.
TEST(ExpArray, VectorPathErrorAndTheInputsItLeavesToExp) {
  const uint32_t lo = std::bit_cast<uint32_t>(-30.0f), hi = std::bit_cast<uint32_t>(30.0f);
  std::vector<float> x, doubt;
  for (uint32_t b = lo; b > 0x80000000u; b -= 61) x.push_back(std::bit_cast<float>(b));
  for (uint32_t b = 0; b <= hi; b += 61) x.push_back(std::bit_cast<float>(b));
  int64_t worst = 0;
  for (float v : x) {
    bool near = false;
    const double fast = internal::exp_float::Exp(static_cast<double>(v), &near);
    const double exact = Exp(static_cast<double>(v));
    const int64_t ulps = std::bit_cast<int64_t>(fast) - std::bit_cast<int64_t>(exact);
    worst = std::max(worst, ulps < 0 ? -ulps : ulps);
    if (near) doubt.push_back(v);
  }
  EXPECT_LE(worst, 64) << "the vector path's error exceeds its midpoint margin's assumption";
  // About 2 x 2^12 / 2^29 of the inputs: some hundreds.
  EXPECT_GT(doubt.size(), 100u);
  EXPECT_LT(doubt.size(), 2000u);
  ExpectSameBits(doubt, "inputs near a float midpoint");
}

TEST(ExpArray, SameBitsAtTheEdges) {
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> x = {0.0f, -0.0f, inf, -inf, std::numeric_limits<float>::quiet_NaN(),
                          -std::numeric_limits<float>::quiet_NaN(),
                          std::numeric_limits<float>::denorm_min(),
                          -std::numeric_limits<float>::denorm_min(),
                          std::numeric_limits<float>::min(), std::numeric_limits<float>::max(),
                          std::numeric_limits<float>::lowest(),
                          88.72283f, 88.72284f, -87.33654f, -103.972f, -103.973f, -104.0f};
  // Around the vector path's range ends and the scalar Exp's cut-offs.
  for (float c : {-708.0f, 709.0f, 709.7827f, -745.1332f, -0.5f * 0.6931472f}) {
    float a = c, b = c;
    for (int i = 0; i < 64; ++i) {
      x.push_back(a);
      x.push_back(b);
      a = std::nextafter(a, -inf);
      b = std::nextafter(b, inf);
    }
  }
  ExpectSameBits(x, "edge values");
}

TEST(ExpArray, EveryLengthAndInPlace) {
  Pcg64 rng(12);
  for (const Impl& impl : Supported()) {
    for (int n = 0; n <= 100; ++n) {
      std::vector<float> x(static_cast<size_t>(n));
      for (float& v : x) v = static_cast<float>(rng.Uniform(-800, 800));
      std::vector<float> out(x.size() + 1, 7.0f);  // one guard element
      impl.fn(x.data(), n, out.data());
      EXPECT_EQ(out[static_cast<size_t>(n)], 7.0f) << "wrote past the end, n = " << n;
      std::vector<float> in_place = x;
      impl.fn(in_place.data(), n, in_place.data());
      for (int j = 0; j < n; ++j) {
        const uint32_t want = std::bit_cast<uint32_t>(Exp(x[static_cast<size_t>(j)]));
        EXPECT_EQ(std::bit_cast<uint32_t>(out[static_cast<size_t>(j)]), want)
            << NnKernelName(impl.kernel) << " n " << n << " j " << j;
        EXPECT_EQ(std::bit_cast<uint32_t>(in_place[static_cast<size_t>(j)]), want)
            << "in place, " << NnKernelName(impl.kernel) << " n " << n << " j " << j;
      }
    }
  }
}

TEST(ExpArray, DispatchesToTheKernelInUse) {
  std::vector<float> x = {-1.5f, 0.25f, 3.0f}, out(3);
  ExpArray(x.data(), 3, out.data());
  for (size_t j = 0; j < x.size(); ++j) EXPECT_EQ(out[j], Exp(x[j]));
}

}  // namespace
}  // namespace qpole
