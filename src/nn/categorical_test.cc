#include "nn/categorical.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/portable_math.h"

namespace qpole {
namespace {

// Support 0, 1, ..., n-1 (delta 1).
CategoricalSupport Unit(int n) { return {n, 0.0, static_cast<double>(n - 1)}; }

std::vector<double> Project(const CategoricalSupport& s, double r, double disc,
                            const std::vector<double>& p) {
  std::vector<double> m(p.size());
  ProjectDistribution<double>(s, r, disc, p.data(), m.data());
  return m;
}

TEST(ProjectDistribution, AllMassBeyondVmaxGoesToTheLastAtom) {
  const auto m = Project(Unit(5), 10.0, 0.9, {0.1, 0.2, 0.3, 0.25, 0.15});
  EXPECT_EQ(m, (std::vector<double>{0, 0, 0, 0, 1.0}));
  const auto low = Project(Unit(5), -3.0, 0.5, {0.1, 0.2, 0.3, 0.25, 0.15});
  EXPECT_EQ(low, (std::vector<double>{1.0, 0, 0, 0, 0}));
}

TEST(ProjectDistribution, PointExactlyOnAnAtomKeepsItsMass) {
  // r + 1 * z_j = z_{j+1}: every b_j is an integer (l == u), so a
  // projection that splits by (u - b) and (b - l) would lose all the mass.
  const std::vector<double> p = {0.1, 0.2, 0.3, 0.25, 0.15};
  const auto m = Project(Unit(5), 1.0, 1.0, p);
  EXPECT_EQ(m, (std::vector<double>{0, 0.1, 0.2, 0.3, 0.4}));
}

TEST(ProjectDistribution, TerminalPutsAllMassAtTheReward) {
  const std::vector<double> p = {0.1, 0.2, 0.3, 0.25, 0.15};
  EXPECT_EQ(Project(Unit(5), 2.0, 0.0, p), (std::vector<double>{0, 0, 1.0, 0, 0}));
  // Between two atoms: split by distance.
  const auto m = Project(Unit(5), 2.25, 0.0, p);
  EXPECT_DOUBLE_EQ(m[2], 0.75);
  EXPECT_DOUBLE_EQ(m[3], 0.25);
  EXPECT_EQ(m[0] + m[1] + m[4], 0.0);
}

TEST(ProjectDistribution, ThreeStepDiscountGammaCubed) {
  // n = 3, gamma = 0.5: discount 0.125 on atoms 0..8.
  const double disc = 0.5 * 0.5 * 0.5;
  std::vector<double> p(9, 0.0);
  p[8] = 1.0;  // 1 + 0.125 * 8 = 2: exactly atom 2
  EXPECT_EQ(Project(Unit(9), 1.0, disc, p)[2], 1.0);
  p[8] = 0.0;
  p[4] = 1.0;  // 1 + 0.125 * 4 = 1.5: half on atoms 1 and 2
  const auto m = Project(Unit(9), 1.0, disc, p);
  EXPECT_DOUBLE_EQ(m[1], 0.5);
  EXPECT_DOUBLE_EQ(m[2], 0.5);
  // A general distribution keeps its mass and its mean r + disc * E[z]
  // (no clipping here).
  std::vector<double> q = {0.05, 0.1, 0.15, 0.2, 0.1, 0.1, 0.1, 0.1, 0.1};
  const auto mq = Project(Unit(9), 1.0, disc, q);
  double mass = 0, mean = 0, mean_q = 0;
  for (int j = 0; j < 9; ++j) {
    mass += mq[j];
    mean += j * mq[j];
    mean_q += j * q[j];
  }
  EXPECT_NEAR(mass, 1.0, 1e-15);
  EXPECT_NEAR(mean, 1.0 + disc * mean_q, 1e-12);
}

TEST(ProjectDistribution, NonUnitSupportMatchesHandComputation) {
  // Atoms 0, 25, 50, 75, 100; r = 10, discount 0.5 of atom 50 -> 35,
  // b = 1.4: 0.6 to atom 1, 0.4 to atom 2.
  const CategoricalSupport s{5, 0.0, 100.0};
  const auto m = Project(s, 10.0, 0.5, {0, 0, 1.0, 0, 0});
  EXPECT_NEAR(m[1], 0.6, 1e-12);
  EXPECT_NEAR(m[2], 0.4, 1e-12);
}

TEST(Softmax, StableForLargeLogits) {
  const std::vector<double> x = {1000.0, 1001.0, 999.0};
  std::vector<double> p(3), lp(3);
  Softmax(x.data(), 3, p.data());
  LogSoftmax(x.data(), 3, lp.data());
  const double z = std::exp(-1.0) + 1.0 + std::exp(-2.0);
  EXPECT_NEAR(p[1], 1.0 / z, 1e-15);
  for (int j = 0; j < 3; ++j) {
    EXPECT_TRUE(std::isfinite(lp[j]));
    EXPECT_NEAR(std::exp(lp[j]), p[j], 1e-12);  // x - lse at |x| ~ 1000
  }
}

TEST(CategoricalCrossEntropy, GradientMatchesFiniteDifferences) {
  const int n = 7;
  std::vector<double> logits = {0.3, -1.2, 2.0, 0.0, 0.7, -0.4, 1.1};
  std::vector<double> m = {0.0, 0.1, 0.4, 0.0, 0.3, 0.2, 0.0};
  std::vector<double> grad(n), unused(n);
  const double scale = 0.37;
  const double loss = CategoricalCrossEntropy<double>(logits.data(), m.data(), n, scale,
                                                      grad.data());
  // Direct value: -sum m log softmax.
  std::vector<double> lp(n);
  LogSoftmax(logits.data(), n, lp.data());
  double direct = 0;
  for (int j = 0; j < n; ++j) direct -= m[j] * lp[j];
  EXPECT_NEAR(loss, direct, 1e-14);
  const double h = 1e-6;
  for (int j = 0; j < n; ++j) {
    std::vector<double> up = logits, down = logits;
    up[j] += h;
    down[j] -= h;
    const double lu = CategoricalCrossEntropy<double>(up.data(), m.data(), n, 1.0, unused.data());
    const double ld = CategoricalCrossEntropy<double>(down.data(), m.data(), n, 1.0, unused.data());
    EXPECT_NEAR(grad[j], scale * (lu - ld) / (2 * h), 1e-8) << j;
  }
}

}  // namespace
}  // namespace qpole

namespace qpole {
namespace {

// The batched forms give the bits of the one-block functions, for any
// number of blocks (partial groups included) and logits that span Exp's
// vector and scalar paths.
TEST(SoftmaxBlocks, SameBitsAsSoftmaxPerBlock) {
  const CategoricalSupport support{51, 0.0, 100.0};
  uint64_t state = 12345;
  auto next = [&state] {  // a fixed LCG: any spread of values will do
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<float>(static_cast<int64_t>(state >> 11) % 200000) / 1000.0f - 100.0f;
  };
  for (int count : {1, 7, 8, 9, 17, 128}) {
    std::vector<float> x(51 * static_cast<size_t>(count));
    for (float& v : x) v = next();
    x[3] = 1e30f;  // a block whose shifted logits leave Exp's vector range
    std::vector<float> want = x, got = x;
    for (int c = 0; c < count; ++c) Softmax(want.data() + c * 51, 51, want.data() + c * 51);
    SoftmaxBlocks(got.data(), 51, count);
    for (size_t j = 0; j < x.size(); ++j) {
      ASSERT_EQ(std::bit_cast<uint32_t>(got[j]), std::bit_cast<uint32_t>(want[j]))
          << "count " << count << " element " << j;
    }
    std::vector<float> q(static_cast<size_t>(count));
    ExpectedValues(support, static_cast<const float*>(got.data()), count, q.data());
    for (int c = 0; c < count; ++c) {
      EXPECT_EQ(std::bit_cast<uint32_t>(q[c]),
                std::bit_cast<uint32_t>(ExpectedValue(support, want.data() + c * 51)))
          << "count " << count << " block " << c;
    }
  }
}

// The batched cross-entropy against its recurrence written out one sample
// and one atom at a time with the scalar Exp and Log.
TEST(CategoricalCrossEntropyBlocks, SameBitsAsTheScalarRecurrence) {
  uint64_t state = 777;
  auto next = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<float>(static_cast<int64_t>(state >> 11) % 200000) / 1000.0f - 100.0f;
  };
  constexpr int n = 51;
  for (int count : {1, 5, 8, 9, 64}) {
    const size_t size = static_cast<size_t>(n) * count;
    std::vector<float> x(size), m(size), scale(count), got(size, -1.0f);
    for (float& v : x) v = next();
    x[5] = 1e30f;  // shifted logits outside Exp's vector range
    for (int c = 0; c < count; ++c) {
      for (int j = 0; j < n; ++j) m[c * n + j] = (c + j) % 4 == 0 ? 0.25f / 13 : 0.0f;
      scale[c] = 0.5f + static_cast<float>(c) / 64;
    }
    std::vector<double> loss(count, -1.0);
    CategoricalCrossEntropyBlocks<float>(x.data(), m.data(), n, count, scale.data(),
                                         got.data(), loss.data());
    for (int c = 0; c < count; ++c) {
      const float* xc = x.data() + c * n;
      const float* mc = m.data() + c * n;
      float mx = xc[0];
      for (int j = 1; j < n; ++j) mx = std::max(mx, xc[j]);
      float p[n], sum = 0;
      for (int j = 0; j < n; ++j) sum += p[j] = Exp(xc[j] - mx);
      const float lse = mx + Log(sum), inv = 1.0f / sum;
      double want = 0;
      for (int j = 0; j < n; ++j) {
        want -= static_cast<double>(mc[j]) * static_cast<double>(xc[j] - lse);
        const float g = scale[c] * (p[j] * inv - mc[j]);
        ASSERT_EQ(std::bit_cast<uint32_t>(got[c * n + j]), std::bit_cast<uint32_t>(g))
            << "count " << count << " sample " << c << " atom " << j;
      }
      EXPECT_EQ(std::bit_cast<uint64_t>(loss[c]), std::bit_cast<uint64_t>(want))
          << "count " << count << " sample " << c;
    }
  }
}

TEST(ProjectDistributions, SameBitsAsOneCallPerSample) {
  const CategoricalSupport support{51, 0.0, 100.0};
  for (int count : {1, 3, 4, 5, 64}) {
    std::vector<float> probs(51 * static_cast<size_t>(count)), rewards(count), discounts(count);
    std::vector<const float*> ptrs(count);
    for (int c = 0; c < count; ++c) {
      float sum = 0;
      for (int j = 0; j < 51; ++j) sum += probs[c * 51 + j] = 1.0f + static_cast<float>((c * 7 + j * 13) % 17);
      for (int j = 0; j < 51; ++j) probs[c * 51 + j] /= sum;
      rewards[c] = c % 3 == 0 ? 1.0f : 2.5f + c;
      discounts[c] = c % 5 == 4 ? 0.0f : 0.970299f;  // terminal, or gamma^3
      ptrs[c] = probs.data() + c * 51;
    }
    std::vector<float> got(51 * static_cast<size_t>(count), -1.0f), want(got.size());
    ProjectDistributions<float>(support, count, rewards.data(), discounts.data(), ptrs.data(),
                                got.data(), 51);
    for (int c = 0; c < count; ++c) {
      ProjectDistribution<float>(support, rewards[c], discounts[c], ptrs[c], want.data() + c * 51);
    }
    for (size_t j = 0; j < got.size(); ++j) {
      ASSERT_EQ(std::bit_cast<uint32_t>(got[j]), std::bit_cast<uint32_t>(want[j]))
          << "count " << count << " element " << j;
    }
  }
}

}  // namespace
}  // namespace qpole
