// qpole::Exp and qpole::Log: accuracy against glibc, special values, and a
// checksum of their bits over fixed inputs recorded on the development
// machine, which every other machine must reproduce (the point of them).
#include "core/portable_math.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/random.h"

namespace qpole {
namespace {

// Distance in units in the last place between two finite doubles of the
// same sign.
int64_t UlpDistance(double a, double b) {
  const int64_t ia = std::bit_cast<int64_t>(a), ib = std::bit_cast<int64_t>(b);
  return ia > ib ? ia - ib : ib - ia;
}

struct Agreement {
  int64_t max_ulp = 0;
  int64_t differing = 0;
};

template <typename Fn, typename Ref, typename Draw>
Agreement Compare(Fn fn, Ref ref, Draw draw, int n) {
  Agreement a;
  for (int i = 0; i < n; ++i) {
    const double x = draw();
    const int64_t d = UlpDistance(fn(x), ref(x));
    a.max_ulp = std::max(a.max_ulp, d);
    a.differing += d != 0;
  }
  return a;
}

constexpr int kDraws = 2000000;

TEST(PortableMathTest, ExpIsWithinOneUlpOfGlibc) {
  Pcg64 rng(1);
  // The softmax range (-50, 50], then the whole finite, normal range.
  for (double range : {1.0, 50.0, 700.0}) {
    const Agreement a = Compare([](double x) { return Exp(x); },
                                [](double x) { return std::exp(x); },
                                [&] { return rng.Uniform(-range, range); }, kDraws);
    EXPECT_LE(a.max_ulp, 1) << "range " << range;
    // glibc is within 0.52 ulp, qpole::Exp within 1 (faithful): they
    // disagree on 9.4-9.7 % of these inputs (measured).
    EXPECT_LT(a.differing, kDraws * 15 / 100) << "range " << range;
  }
}

TEST(PortableMathTest, LogIsWithinOneUlpOfGlibc) {
  Pcg64 rng(2);
  // Near 1 (the hardest case relative to the result), (0, 2], then
  // magnitudes from 1e-300 to 1e300 (log-uniform).
  const Agreement near1 = Compare([](double x) { return Log(x); },
                                  [](double x) { return std::log(x); },
                                  [&] { return 1.0 + rng.Uniform(-1e-3, 1e-3); }, kDraws);
  EXPECT_LE(near1.max_ulp, 1);
  const Agreement unit = Compare([](double x) { return Log(x); },
                                 [](double x) { return std::log(x); },
                                 [&] { return 2.0 * (1.0 - rng.NextDouble()); }, kDraws);
  EXPECT_LE(unit.max_ulp, 1);
  EXPECT_LT(unit.differing, kDraws * 15 / 100);  // measured: 7.6 %
  const Agreement wide = Compare([](double x) { return Log(x); },
                                 [](double x) { return std::log(x); },
                                 [&] { return std::exp(rng.Uniform(-690.0, 690.0)); }, kDraws);
  EXPECT_LE(wide.max_ulp, 1);
}

TEST(PortableMathTest, SpecialValues) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(Exp(0.0), 1.0);
  EXPECT_EQ(Exp(1000.0), inf);
  EXPECT_EQ(Exp(-1000.0), 0.0);
  EXPECT_EQ(Exp(-inf), 0.0);
  EXPECT_EQ(Exp(inf), inf);
  EXPECT_TRUE(std::isnan(Exp(nan)));
  EXPECT_EQ(Exp(709.78), std::exp(709.78));
  // Subnormal results: within one subnormal step of glibc.
  EXPECT_LE(UlpDistance(Exp(-740.0), std::exp(-740.0)), 1);
  EXPECT_EQ(Log(1.0), 0.0);
  EXPECT_EQ(Log(0.0), -inf);
  EXPECT_EQ(Log(-0.0), -inf);
  EXPECT_EQ(Log(inf), inf);
  EXPECT_TRUE(std::isnan(Log(-1.0)));
  EXPECT_TRUE(std::isnan(Log(nan)));
  EXPECT_EQ(Log(std::numeric_limits<double>::denorm_min()),
            std::log(std::numeric_limits<double>::denorm_min()));
  EXPECT_LE(UlpDistance(Log(3e-310), std::log(3e-310)), 1);
  EXPECT_EQ(Log(2.0), std::log(2.0));
  EXPECT_EQ(Exp(1.0f), std::exp(1.0f));
  EXPECT_EQ(Log(10.0f), std::log(10.0f));
}

// PowArray is Pow, bit for bit: priorities' and importance weights' ranges,
// every exponent of x (subnormal, huge: the scalar fallback), results that
// overflow or underflow, special x values, and odd lengths, in place.
TEST(PortableMathTest, PowArrayEqualsPow) {
  Pcg64 rng(21);
  std::vector<double> x;
  for (int i = 0; i < 20000; ++i) x.push_back(rng.Uniform(1e-6, 50.0));
  for (int i = 0; i < 20000; ++i) x.push_back(1.0 + rng.Uniform(0.0, 1e4));
  for (int i = 0; i < 20000; ++i) {
    const uint64_t bits = rng.NextUint64() & 0x7FFFFFFFFFFFFFFFull;  // positive
    x.push_back(std::bit_cast<double>(bits));
  }
  const double inf = std::numeric_limits<double>::infinity();
  for (double v : {0.0, -0.0, -1.0, inf, std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::denorm_min(),
                   std::numeric_limits<double>::min(), std::numeric_limits<double>::max()}) {
    x.push_back(v);
  }
  for (double y : {0.6, 0.5, 1.0, -0.4, -1.0, 0.0, 300.0, -300.0}) {
    for (size_t n : {x.size(), size_t{1}, size_t{17}}) {
      std::vector<double> out(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n));
      PowArray(out.data(), y, static_cast<std::ptrdiff_t>(n), out.data());
      int64_t bad = 0;
      for (size_t k = 0; k < n; ++k) {
        const double want = Pow(x[k], y);
        if (std::bit_cast<uint64_t>(out[k]) != std::bit_cast<uint64_t>(want) &&
            bad++ == 0) {
          ADD_FAILURE() << "y " << y << " x " << x[k] << ": " << out[k] << " vs " << want;
        }
      }
      EXPECT_EQ(bad, 0) << "y " << y << " n " << n;
    }
  }
}

// FNV-1a over the bits of Exp and Log on 10^5 fixed inputs. The constants
// were recorded on the development machine (x86-64, AVX-512); a different
// value on another machine means the functions are not portable.
TEST(PortableMathTest, BitsMatchTheRecordedChecksum) {
  uint64_t h = 0xcbf29ce484222325ull;
  auto mix = [&](double v) {
    const uint64_t b = std::bit_cast<uint64_t>(v);
    for (int i = 0; i < 8; ++i) {
      h ^= (b >> (8 * i)) & 0xff;
      h *= 0x100000001b3ull;
    }
  };
  Pcg64 rng(3);
  for (int i = 0; i < 100000; ++i) {
    mix(Exp(rng.Uniform(-60.0, 60.0)));
    mix(Log(rng.Uniform(0.0, 4.0)));
  }
  EXPECT_EQ(h, 0x68d02a2551821e56ull) << std::hex << "got 0x" << h;
}

}  // namespace
}  // namespace qpole
