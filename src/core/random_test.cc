// SeedSequence / PCG64 against numpy 1.24.2 (tests/data/numpy_reference.json,
// made by tools/gen_numpy_reference.py), and statistical sanity of the
// qpole-only draws (UniformInt, Normal) with fixed seeds and thresholds.
#include "core/random.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/portable_math.h"

namespace qpole {
namespace {

using nlohmann::json;

const json& Reference() {
  static const json ref = [] {
    std::ifstream in(std::string(QPOLE_TEST_DATA_DIR) +
                     "/numpy_reference.json");
    if (!in) throw std::runtime_error("cannot open numpy_reference.json");
    return json::parse(in);
  }();
  return ref;
}

std::vector<uint64_t> U64s(const json& v) {
  return v.get<std::vector<uint64_t>>();
}

TEST(Pcg64Test, RandomRawMatchesNumpy) {
  ASSERT_FALSE(Reference()["random_raw"].empty());
  for (const json& e : Reference()["random_raw"]) {
    const uint64_t seed = e["seed"].get<uint64_t>();
    Pcg64 rng(seed);
    for (uint64_t want : U64s(e["values"])) {
      EXPECT_EQ(rng.NextUint64(), want) << "seed " << seed;
    }
  }
}

TEST(SeedSequenceTest, SpawnKeysMatchNumpy) {
  ASSERT_FALSE(Reference()["spawned"].empty());
  for (const json& e : Reference()["spawned"]) {
    const uint64_t seed = e["seed"].get<uint64_t>();
    const std::vector<uint64_t> key = U64s(e["spawn_key"]);
    const SeedSequence seq(seed, key);
    EXPECT_EQ(seq.GenerateState64(4), U64s(e["state64"]))
        << "seed " << seed << " key size " << key.size();
    EXPECT_EQ(DeriveSeed(seed, key), U64s(e["state64"])[0]);
    Pcg64 rng(seq);
    for (uint64_t want : U64s(e["raw"])) EXPECT_EQ(rng.NextUint64(), want);
    if (key.size() == 2) {
      // MakeStream(seed, stream, index) is SeedSequence(seed, {stream, index}).
      Pcg64 stream = MakeStream(seed, static_cast<Stream>(key[0]), key[1]);
      for (uint64_t want : U64s(e["raw"])) EXPECT_EQ(stream.NextUint64(), want);
    }
  }
}

TEST(SeedSequenceTest, GenerateState32MatchesNumpy) {
  ASSERT_FALSE(Reference()["generate_state32"].empty());
  bool saw_long_entropy = false;
  for (const json& e : Reference()["generate_state32"]) {
    const auto words = e["entropy_words"].get<std::vector<uint32_t>>();
    const size_t n = e["n"].get<size_t>();
    const auto want = e["values"].get<std::vector<uint32_t>>();
    EXPECT_EQ(SeedSequence(words).GenerateState32(n), want);
    if (words.size() <= 2) {
      const uint64_t v =
          words[0] | (words.size() == 2 ? uint64_t{words[1]} << 32 : 0);
      EXPECT_EQ(SeedSequence(v).GenerateState32(n), want) << v;
    } else {
      saw_long_entropy = true;  // more words than the pool: the second mix loop
    }
  }
  EXPECT_TRUE(saw_long_entropy);
}

TEST(Pcg64Test, DoublesAndFloatsMatchNumpy) {
  for (const json& e : Reference()["doubles"]) {
    Pcg64 rng(e["seed"].get<uint64_t>());
    for (double want : e["values"].get<std::vector<double>>()) {
      EXPECT_EQ(std::bit_cast<uint64_t>(rng.NextDouble()),
                std::bit_cast<uint64_t>(want));
    }
  }
  for (const json& e : Reference()["floats"]) {
    Pcg64 rng(e["seed"].get<uint64_t>());
    for (double want : e["values"].get<std::vector<double>>()) {
      EXPECT_EQ(static_cast<double>(rng.NextFloat()), want);
    }
  }
  ASSERT_FALSE(Reference()["mixed"].empty());
  for (const json& e : Reference()["mixed"]) {
    Pcg64 rng(e["seed"].get<uint64_t>());
    for (const json& draw : e["sequence"]) {
      if (draw.contains("float")) {
        EXPECT_EQ(static_cast<double>(rng.NextFloat()),
                  draw["float"].get<double>());
      } else {
        EXPECT_EQ(rng.NextDouble(), draw["double"].get<double>());
      }
    }
  }
}

TEST(Pcg64Test, UniformMatchesNumpyUniform) {
  // Generator.uniform(-0.05, 0.05, size=4), as CartPole's reset draws it.
  ASSERT_FALSE(Reference()["cartpole_resets"].empty());
  for (const json& e : Reference()["cartpole_resets"]) {
    Pcg64 rng(e["seed"].get<uint64_t>());
    for (double want : e["state"].get<std::vector<double>>()) {
      EXPECT_EQ(std::bit_cast<uint64_t>(rng.Uniform(-0.05, 0.05)),
                std::bit_cast<uint64_t>(want));
    }
  }
}

TEST(Pcg64Test, UniformIntInRange) {
  Pcg64 rng(2024);
  for (uint64_t n :
       {uint64_t{1}, uint64_t{2}, uint64_t{3}, uint64_t{7}, uint64_t{1} << 32,
        (uint64_t{1} << 63) + 1, ~uint64_t{0}}) {
    for (int i = 0; i < 2000; ++i) ASSERT_LT(rng.UniformInt(n), n) << n;
  }
  EXPECT_EQ(rng.UniformInt(1), 0u);
}

TEST(Pcg64Test, UniformIntRoughlyUniform) {
  // Pearson chi-square over 10 cells; 9 degrees of freedom, critical value
  // 27.88 at p = 0.001. Fixed seed, so the statistic is fixed too.
  constexpr int kCells = 10;
  constexpr int kDraws = 200000;
  Pcg64 rng(7);
  std::vector<int> counts(kCells, 0);
  for (int i = 0; i < kDraws; ++i) ++counts[rng.UniformInt(kCells)];
  const double expected = static_cast<double>(kDraws) / kCells;
  double chi2 = 0.0;
  for (int c : counts) chi2 += (c - expected) * (c - expected) / expected;
  EXPECT_LT(chi2, 27.88);
  // A non-power-of-two range large enough that modulo bias would show:
  // n = 3 * 2^62 puts 2/3 of `x % n` in the lower half under plain modulo.
  const uint64_t n = 3 * (uint64_t{1} << 62);
  int low_half = 0;
  for (int i = 0; i < 30000; ++i) low_half += rng.UniformInt(n) < n / 2;
  EXPECT_NEAR(low_half / 30000.0, 0.5, 0.02);
}

TEST(Pcg64Test, NormalHasUnitVariance) {
  Pcg64 rng(99);
  constexpr int kDraws = 200000;
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const double z = rng.Normal();
    sum += z;
    sum_sq += z * z;
  }
  const double mean = sum / kDraws;
  const double var = sum_sq / kDraws - mean * mean;
  // Standard errors: 0.0022 for the mean, 0.0032 for the variance.
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(var, 1.0, 0.015);
}

// The polar method written out one pair at a time with the scalar Log: the
// values FillNormal (and so Normal) must give, for counts within and beyond
// one internal chunk (64 pairs), and the generator's state after them.
TEST(Pcg64Test, FillNormalFollowsThePolarRecurrence) {
  for (const size_t n : {1, 2, 127, 128, 129, 1000}) {
    Pcg64 ref(77), rng(77);
    std::vector<double> want;
    while (want.size() < n) {  // an odd n leaves want[n] buffered
      double u, v, s;
      do {
        u = 2.0 * ref.NextDouble() - 1.0;
        v = 2.0 * ref.NextDouble() - 1.0;
        s = u * u + v * v;
      } while (s >= 1.0 || s == 0.0);
      const double f = std::sqrt(-2.0 * Log(s) / s);
      want.push_back(u * f);
      want.push_back(v * f);
    }
    std::vector<double> got(n);
    rng.FillNormal(got);
    for (size_t i = 0; i < n; ++i) {
      ASSERT_EQ(std::bit_cast<uint64_t>(got[i]), std::bit_cast<uint64_t>(want[i]))
          << "draw " << i << " of " << n;
    }
    EXPECT_EQ(rng.GetState().state_lo, ref.GetState().state_lo) << n;
    EXPECT_EQ(rng.GetState().state_hi, ref.GetState().state_hi) << n;
    EXPECT_EQ(rng.GetState().has_normal, n % 2 == 1) << n;
    if (n % 2 == 1) {
      EXPECT_EQ(rng.Normal(), want[n]) << n;
    }
  }
}

// Many draws at once or one at a time: the same values and the same state
// after, from a buffered or an empty half, for odd and even counts and
// counts beyond one internal chunk.
TEST(Pcg64Test, FillNormalEqualsNormalDraws) {
  for (const bool buffered : {false, true}) {
    for (const size_t n : {0, 1, 2, 3, 68, 127, 128, 129, 413, 1000}) {
      Pcg64 one(2024), many(2024);
      if (buffered) {
        one.Normal();
        many.Normal();
      }
      std::vector<double> expected(n), got(n, -1.0);
      for (double& z : expected) z = one.Normal();
      many.FillNormal(got);
      for (size_t i = 0; i < n; ++i) {
        ASSERT_EQ(std::bit_cast<uint64_t>(got[i]), std::bit_cast<uint64_t>(expected[i]))
            << "draw " << i << " of " << n << (buffered ? ", buffered" : "");
      }
      EXPECT_EQ(many.GetState(), one.GetState()) << n << (buffered ? ", buffered" : "");
      EXPECT_EQ(many.Normal(), one.Normal());
    }
  }
}

TEST(Pcg64Test, GetSetStateRoundTripsIncludingBufferedHalves) {
  Pcg64 rng(31337);
  rng.NextFloat();  // leaves the upper 32 bits buffered
  rng.Normal();     // leaves the second normal buffered
  const Pcg64::State saved = rng.GetState();
  EXPECT_TRUE(saved.has_uint32);
  EXPECT_TRUE(saved.has_normal);
  std::vector<float> floats;
  std::vector<double> normals;
  std::vector<uint64_t> raws;
  for (int i = 0; i < 5; ++i) {
    floats.push_back(rng.NextFloat());
    normals.push_back(rng.Normal());
    raws.push_back(rng.NextUint64());
  }
  Pcg64 other(1);
  other.SetState(saved);
  EXPECT_EQ(other.GetState(), saved);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(other.NextFloat(), floats[i]);
    EXPECT_EQ(other.Normal(), normals[i]);
    EXPECT_EQ(other.NextUint64(), raws[i]);
  }
  EXPECT_EQ(other.GetState(), rng.GetState());
}

TEST(MakeStreamTest, StreamsAreDistinct) {
  Pcg64 a = MakeStream(5, Stream::kExploration);
  Pcg64 b = MakeStream(5, Stream::kReplay);
  Pcg64 c = MakeStream(5, Stream::kExploration, 1);
  Pcg64 d = MakeStream(6, Stream::kExploration);
  const uint64_t va = a.NextUint64();
  EXPECT_NE(va, b.NextUint64());
  EXPECT_NE(va, c.NextUint64());
  EXPECT_NE(va, d.NextUint64());
  EXPECT_EQ(va, MakeStream(5, Stream::kExploration).NextUint64());
}

}  // namespace
}  // namespace qpole
