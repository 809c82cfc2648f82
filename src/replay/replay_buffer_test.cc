#include "replay/replay_buffer.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <set>
#include <vector>

#include "core/error.h"
#include "core/portable_math.h"

namespace qpole {
namespace {

// Transition k has obs = (k, k+0.25, k+0.5, k+0.75), next_obs = -obs,
// action k % 2, reward 1 + k, terminated when k % 3 == 0, discount
// 0.5 + k / 1024.
float NumberedDiscount(int k) { return 0.5f + static_cast<float>(k) / 1024.0f; }
void AddNumbered(ReplayBuffer& buffer, int k) {
  const float f = static_cast<float>(k);
  const std::array<float, 4> obs = {f, f + 0.25f, f + 0.5f, f + 0.75f};
  const std::array<float, 4> next = {-obs[0], -obs[1], -obs[2], -obs[3]};
  buffer.Add(obs, k % 2, 1.0f + f, next, k % 3 == 0, NumberedDiscount(k));
}

// Checks that column i of `batch` is one complete numbered transition and
// returns its number. Uniform replay's weights are 1.
int CheckColumn(const ReplayBatch& batch, int i, bool unit_weight = true) {
  const int k = static_cast<int>(batch.obs(0, i));
  const float f = static_cast<float>(k);
  EXPECT_EQ(batch.obs(1, i), f + 0.25f);
  EXPECT_EQ(batch.obs(3, i), f + 0.75f);
  for (int d = 0; d < 4; ++d) EXPECT_EQ(batch.next_obs(d, i), -batch.obs(d, i));
  EXPECT_EQ(batch.actions[i], k % 2);
  EXPECT_EQ(batch.rewards(i), 1.0f + f);
  EXPECT_EQ(batch.terminated(i), k % 3 == 0 ? 1.0f : 0.0f);
  EXPECT_EQ(batch.discounts(i), NumberedDiscount(k));
  if (unit_weight) {
    EXPECT_EQ(batch.weights(i), 1.0f);
  }
  return k;
}

TEST(UniformReplayTest, WrapAroundKeepsTheLastCapacityTransitions) {
  UniformReplay buffer(5);
  for (int k = 0; k < 3; ++k) AddNumbered(buffer, k);
  EXPECT_EQ(buffer.size(), 3u);
  EXPECT_EQ(buffer.position(), 3u);
  for (int k = 3; k < 12; ++k) AddNumbered(buffer, k);
  EXPECT_EQ(buffer.size(), 5u);
  EXPECT_EQ(buffer.capacity(), 5u);
  EXPECT_EQ(buffer.position(), 12u % 5);
  Pcg64 rng(1);
  ReplayBatch batch;
  std::set<int> seen;
  for (int rep = 0; rep < 20; ++rep) {
    buffer.Sample(16, rng, &batch);
    ASSERT_EQ(batch.batch_size(), 16);
    for (int i = 0; i < 16; ++i) {
      const int k = CheckColumn(batch, i);
      seen.insert(k);
      // Slot of transition k is k % capacity.
      EXPECT_EQ(batch.indices[i], k % 5);
    }
  }
  EXPECT_EQ(seen, (std::set<int>{7, 8, 9, 10, 11}));
}

TEST(UniformReplayTest, SamplesOnlyFilledSlots) {
  UniformReplay buffer(100);
  for (int k = 0; k < 3; ++k) AddNumbered(buffer, k);
  Pcg64 rng(2);
  ReplayBatch batch;
  std::set<int> seen;
  for (int rep = 0; rep < 10; ++rep) {
    buffer.Sample(8, rng, &batch);
    for (int i = 0; i < 8; ++i) seen.insert(CheckColumn(batch, i));
  }
  EXPECT_EQ(seen, (std::set<int>{0, 1, 2}));
}

// Each draw is rng.UniformInt(size()) in batch order (documented contract).
TEST(UniformReplayTest, DrawsAreUniformIntInBatchOrder) {
  UniformReplay buffer(10);
  for (int k = 0; k < 7; ++k) AddNumbered(buffer, k);
  Pcg64 rng(3), replay(3);
  ReplayBatch batch;
  buffer.Sample(32, rng, &batch);
  for (int i = 0; i < 32; ++i) {
    EXPECT_EQ(batch.indices[i], static_cast<int64_t>(replay.UniformInt(7)));
  }
}

// Pearson chi-square over 50 slots from 50,000 draws with a fixed seed.
// Under uniform sampling the statistic has 49 degrees of freedom; P(chi2 >
// 85.35) = 0.001. A sampler that favours recent entries, skips a slot or
// draws from the wrong range gives values in the thousands.
TEST(UniformReplayTest, SamplingIsRoughlyUniform) {
  const int capacity = 50;
  UniformReplay buffer(capacity);
  for (int k = 0; k < 75; ++k) AddNumbered(buffer, k);  // wrapped
  Pcg64 rng(4);
  ReplayBatch batch;
  std::vector<int> counts(capacity, 0);
  const int batches = 781, batch_size = 64;  // 49,984 draws
  for (int b = 0; b < batches; ++b) {
    buffer.Sample(batch_size, rng, &batch);
    for (int i = 0; i < batch_size; ++i) ++counts[batch.indices[i]];
  }
  const double expected = static_cast<double>(batches) * batch_size / capacity;
  double chi2 = 0.0;
  for (int c : counts) chi2 += (c - expected) * (c - expected) / expected;
  EXPECT_LT(chi2, 85.35);
  for (int c : counts) EXPECT_GT(c, 0);
}

TEST(UniformReplayTest, SampleReusesTheBatchStorage) {
  UniformReplay buffer(5);
  for (int k = 0; k < 5; ++k) AddNumbered(buffer, k);
  Pcg64 rng(5);
  ReplayBatch batch;
  buffer.Sample(4, rng, &batch);
  const float* obs_data = batch.obs.data();
  const int32_t* actions_data = batch.actions.data();
  buffer.Sample(4, rng, &batch);
  EXPECT_EQ(batch.obs.data(), obs_data);
  EXPECT_EQ(batch.actions.data(), actions_data);
}

TEST(UniformReplayTest, SaveLoadRestoresContentsAndPosition) {
  UniformReplay buffer(5);
  for (int k = 0; k < 8; ++k) AddNumbered(buffer, k);
  BinaryWriter w;
  buffer.Save(w);
  UniformReplay loaded(5);
  BinaryReader r(w.buffer(), "replay.bin");
  loaded.Load(r);
  EXPECT_TRUE(r.AtEnd());
  EXPECT_EQ(loaded.size(), 5u);
  EXPECT_EQ(loaded.position(), 3u);
  // Continuing both gives identical samples, including after more adds.
  AddNumbered(buffer, 8);
  AddNumbered(loaded, 8);
  Pcg64 rng_a(6), rng_b(6);
  ReplayBatch a, b;
  buffer.Sample(40, rng_a, &a);
  loaded.Sample(40, rng_b, &b);
  EXPECT_EQ(a.obs, b.obs);
  EXPECT_EQ(a.next_obs, b.next_obs);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_EQ(a.rewards, b.rewards);
  EXPECT_EQ(a.terminated, b.terminated);
  EXPECT_EQ(a.discounts, b.discounts);
  EXPECT_EQ(a.indices, b.indices);
  // A second save of the loaded buffer is byte-identical to a save of the
  // original.
  BinaryWriter w1, w2;
  buffer.Save(w1);
  loaded.Save(w2);
  EXPECT_EQ(w1.buffer(), w2.buffer());
}

TEST(UniformReplayTest, SaveLoadOfPartlyFilledBuffer) {
  UniformReplay buffer(10);
  for (int k = 0; k < 4; ++k) AddNumbered(buffer, k);
  BinaryWriter w;
  buffer.Save(w);
  UniformReplay loaded(10);
  BinaryReader r(w.buffer(), "replay.bin");
  loaded.Load(r);
  EXPECT_EQ(loaded.size(), 4u);
  EXPECT_EQ(loaded.position(), 4u);
  Pcg64 rng(7);
  ReplayBatch batch;
  loaded.Sample(20, rng, &batch);
  for (int i = 0; i < 20; ++i) EXPECT_LT(CheckColumn(batch, i), 4);
}

TEST(UniformReplayTest, LoadRejectsBadData) {
  UniformReplay buffer(5);
  for (int k = 0; k < 7; ++k) AddNumbered(buffer, k);
  BinaryWriter w;
  buffer.Save(w);
  const std::string& full = w.buffer();
  for (size_t n = 0; n < full.size(); ++n) {
    UniformReplay target(5);
    BinaryReader r(std::string_view(full).substr(0, n), "replay.bin");
    EXPECT_THROW(target.Load(r), Error) << n;
    EXPECT_EQ(target.size(), 0u);  // untouched on failure
  }
  {
    UniformReplay other_capacity(6);
    BinaryReader r(full, "replay.bin");
    EXPECT_THROW(other_capacity.Load(r), Error);
  }
  {
    UniformReplay other_dim(5, 3);
    BinaryReader r(full, "replay.bin");
    EXPECT_THROW(other_dim.Load(r), Error);
  }
  {  // Size below capacity but position elsewhere.
    BinaryWriter bad;
    bad.PutString("qpole.UniformReplay");
    bad.Put<uint32_t>(2);
    bad.Put<uint64_t>(5);
    bad.Put<int32_t>(4);
    bad.Put<uint64_t>(2);
    bad.Put<uint64_t>(4);
    UniformReplay target(5);
    BinaryReader r(bad.buffer(), "replay.bin");
    EXPECT_THROW(target.Load(r), Error);
  }
}

TEST(UniformReplayTest, ConstructorRejectsBadSizes) {
  EXPECT_THROW(UniformReplay(0), Error);
  EXPECT_THROW(UniformReplay(10, 0), Error);
}

TEST(UniformReplayTest, UsableThroughTheInterface) {
  std::unique_ptr<ReplayBuffer> buffer = std::make_unique<UniformReplay>(5000);
  for (int k = 0; k < 100; ++k) AddNumbered(*buffer, k);
  Pcg64 rng(8);
  ReplayBatch batch;
  buffer->Sample(64, rng, &batch);
  std::vector<float> td(64, 1.0f);
  buffer->UpdatePriorities(batch.indices, td);  // a no-op for uniform replay
  for (int i = 0; i < 64; ++i) CheckColumn(batch, i);
  EXPECT_EQ(buffer->size(), 100u);
}

// ---- Sum tree and prioritised replay (Schaul et al. 2016) ----

TEST(SumTreeTest, SumsMinimumAndPrefixSearch) {
  SumTree tree(5);  // 8 leaves inside, 3 of them padding
  EXPECT_EQ(tree.Total(), 0.0);
  EXPECT_EQ(tree.Min(), std::numeric_limits<double>::infinity());
  const double p[5] = {1.0, 2.0, 0.5, 4.0, 0.25};
  for (size_t i = 0; i < 5; ++i) tree.Set(i, p[i]);
  EXPECT_EQ(tree.Total(), 7.75);
  EXPECT_EQ(tree.Min(), 0.25);
  // Prefix sums 0, 1, 3, 3.5, 7.5, 7.75.
  EXPECT_EQ(tree.Find(0.0), 0u);
  EXPECT_EQ(tree.Find(0.999), 0u);
  EXPECT_EQ(tree.Find(1.0), 1u);
  EXPECT_EQ(tree.Find(2.999), 1u);
  EXPECT_EQ(tree.Find(3.0), 2u);
  EXPECT_EQ(tree.Find(3.5), 3u);
  EXPECT_EQ(tree.Find(7.6), 4u);
  EXPECT_EQ(tree.Find(100.0), 4u);  // past the total: the last positive leaf
  tree.Set(3, 1.0);
  EXPECT_EQ(tree.Total(), 4.75);
  tree.Set(4, 0.0);  // emptied: out of Min and never found
  EXPECT_EQ(tree.Min(), 0.5);
  EXPECT_EQ(tree.Find(100.0), 3u);
  EXPECT_EQ(tree.Get(1), 2.0);
}

// Masses on a segment boundary and rounding never select an empty slot.
TEST(SumTreeTest, NeverFindsAnEmptyLeaf) {
  SumTree tree(7);
  tree.Set(0, 0.1);
  tree.Set(2, 0.2);
  tree.Set(5, 0.3);
  for (int k = 0; k <= 1000; ++k) {
    const size_t i = tree.Find(tree.Total() * k / 1000.0);
    EXPECT_GT(tree.Get(i), 0.0) << k;
  }
}

// FindMany is Find for every mass: boundaries, past the total, empty
// leaves and counts that are not a multiple of its 16 lanes.
TEST(SumTreeTest, FindManyEqualsFind) {
  for (size_t n : {1, 5, 7, 64, 1000}) {
    SumTree tree(n);
    uint64_t state = 99 + n;
    auto next = [&state] {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      return static_cast<double>(state >> 11) * 0x1.0p-53;
    };
    for (size_t i = 0; i < n; ++i) tree.Set(i, i % 3 == 1 ? 0.0 : next() + 1e-3);
    if (tree.Total() == 0.0) tree.Set(0, 0.5);
    std::vector<double> mass;
    for (int k = 0; k <= 100; ++k) mass.push_back(tree.Total() * k / 100.0);
    for (int k = 0; k < 37; ++k) mass.push_back(tree.Total() * next());
    mass.push_back(tree.Total() * 2.0);
    std::vector<size_t> got(mass.size(), 12345);
    tree.FindMany(mass.data(), mass.size(), got.data());
    for (size_t k = 0; k < mass.size(); ++k) {
      EXPECT_EQ(got[k], tree.Find(mass[k])) << "n " << n << " mass " << mass[k];
    }
  }
}

// SetMany leaves every node (sums, minima, so Total, Min, Find) as the same
// Set calls in order do: repeated leaves (the last value wins), zeros,
// counts of 0, 1 and 64.
TEST(SumTreeTest, SetManyEqualsSetInOrder) {
  for (size_t n : {1, 7, 64, 1000}) {
    SumTree one(n), many(n);
    uint64_t state = 7 + n;
    auto next = [&state] {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      return state >> 11;
    };
    for (size_t i = 0; i < n; ++i) {
      one.Set(i, 1.0);
      many.Set(i, 1.0);
    }
    for (size_t count : {0, 1, 64, 64}) {
      std::vector<size_t> slot(count);
      std::vector<double> p(count);
      for (size_t c = 0; c < count; ++c) {
        slot[c] = c > 0 && next() % 4 == 0 ? slot[c - 1] : next() % n;  // repeats
        p[c] = next() % 9 == 0 ? 0.0 : static_cast<double>(next() % 1000) * 1e-3 + 1e-4;
        one.Set(slot[c], p[c]);
      }
      many.SetMany(slot.data(), p.data(), count);
      for (size_t i = 0; i < n; ++i) ASSERT_EQ(many.Get(i), one.Get(i)) << "n " << n;
      ASSERT_EQ(many.Total(), one.Total()) << "n " << n << " count " << count;
      ASSERT_EQ(many.Min(), one.Min()) << "n " << n << " count " << count;
      if (one.Total() > 0.0) {
        for (int k = 0; k <= 50; ++k) {
          const double mass = one.Total() * k / 50.0;
          ASSERT_EQ(many.Find(mass), one.Find(mass)) << "n " << n << " k " << k;
        }
      }
    }
  }
}

// Sets the priorities of slots 0..n-1 so that, with alpha = 1 and
// epsilon = 0.5, p_i = td[i] + 0.5.
void SetPriorities(ReplayBuffer& buffer, const std::vector<float>& td) {
  std::vector<int64_t> idx(td.size());
  for (size_t i = 0; i < td.size(); ++i) idx[i] = static_cast<int64_t>(i);
  buffer.UpdatePriorities(idx, td);
}

TEST(PrioritizedReplayTest, NewTransitionsGetTheMaxPriorityAndUpdatesSetIt) {
  PrioritizedReplay buffer(4, 4, /*alpha=*/0.6, /*epsilon=*/1e-6);
  for (int k = 0; k < 3; ++k) AddNumbered(buffer, k);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(buffer.priority(i), 1.0);
  EXPECT_EQ(buffer.priority(3), 0.0);  // empty
  const std::vector<int64_t> idx = {0, 2, 0};
  const std::vector<float> td = {-5.0f, 0.25f, 3.0f};  // slot 0 keeps the last
  buffer.UpdatePriorities(idx, td);
  EXPECT_EQ(buffer.priority(0), Pow(3.0 + 1e-6, 0.6));
  EXPECT_EQ(buffer.priority(1), 1.0);
  EXPECT_EQ(buffer.priority(2), Pow(0.25 + 1e-6, 0.6));
  // The running maximum counts every priority ever set, including 5^0.6.
  EXPECT_EQ(buffer.max_priority(), Pow(5.0 + 1e-6, 0.6));
  AddNumbered(buffer, 3);
  EXPECT_EQ(buffer.priority(3), buffer.max_priority());
  AddNumbered(buffer, 4);  // wraps onto slot 0
  EXPECT_EQ(buffer.priority(0), buffer.max_priority());
}

// Priorities 1, 2, 4 on three transitions (alpha = 1): P = 1/7, 2/7, 4/7.
// With a batch of 7 the strata [j, j+1) of the mass fall 1, 2 and 4 times on
// the three slots whatever the draws; the weights are
// w_i = (N P(i))^-beta / max_k (N P(k))^-beta, by hand.
TEST(PrioritizedReplayTest, StratifiedDrawsAndImportanceWeightsByHand) {
  PrioritizedReplay buffer(8, 4, /*alpha=*/1.0, /*epsilon=*/0.5);
  for (int k = 0; k < 3; ++k) AddNumbered(buffer, k);
  SetPriorities(buffer, {0.5f, 1.5f, 3.5f});
  buffer.set_beta(0.5);
  Pcg64 rng(11);
  ReplayBatch batch;
  buffer.Sample(7, rng, &batch);
  const std::vector<int64_t> expected = {0, 1, 1, 2, 2, 2, 2};
  EXPECT_EQ(batch.indices, expected);
  const double n = 3.0, total = 7.0;
  const double w_max = Pow(n * 1.0 / total, -0.5);  // the smallest p
  for (int i = 0; i < 7; ++i) {
    const int k = CheckColumn(batch, i, /*unit_weight=*/false);
    EXPECT_EQ(k, expected[i]);
    const double p = k == 0 ? 1.0 : k == 1 ? 2.0 : 4.0;
    EXPECT_FLOAT_EQ(batch.weights(i),
                    static_cast<float>(Pow(n * p / total, -0.5) / w_max));
  }
  EXPECT_FLOAT_EQ(batch.weights(6), 0.5f);  // (4 / 1)^-0.5
  // beta = 0: no correction; beta = 1: full correction, 1 / 4 for slot 2.
  buffer.set_beta(0.0);
  buffer.Sample(7, rng, &batch);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(batch.weights(i), 1.0f);
  buffer.set_beta(1.0);
  buffer.Sample(7, rng, &batch);
  EXPECT_FLOAT_EQ(batch.weights(6), 0.25f);
}

// Pearson chi-square of 49,984 draws over 8 slots with priorities 1..8
// (alpha = 1) against P(i) = p_i / 36, fixed seed: 7 degrees of freedom,
// P(chi2 > 24.32) = 0.001. (Stratification only lowers the statistic.)
// Uniform draws would give about 3,800; draws by rank or off by one slot
// give hundreds at least.
TEST(PrioritizedReplayTest, SamplingProportionalToPriority) {
  const int capacity = 8;
  PrioritizedReplay buffer(capacity, 4, /*alpha=*/1.0, /*epsilon=*/0.5);
  for (int k = 0; k < 11; ++k) AddNumbered(buffer, k);  // wrapped
  std::vector<float> td(capacity);
  for (int i = 0; i < capacity; ++i) td[i] = static_cast<float>(i) + 0.5f;
  SetPriorities(buffer, td);  // p_i = i + 1
  buffer.set_beta(0.4);
  Pcg64 rng(12);
  ReplayBatch batch;
  std::vector<int> counts(capacity, 0);
  const int batches = 781, batch_size = 64;
  for (int b = 0; b < batches; ++b) {
    buffer.Sample(batch_size, rng, &batch);
    for (int i = 0; i < batch_size; ++i) ++counts[batch.indices[i]];
  }
  const double draws = static_cast<double>(batches) * batch_size;
  double chi2 = 0.0;
  for (int i = 0; i < capacity; ++i) {
    const double expected = draws * (i + 1) / 36.0;
    chi2 += (counts[i] - expected) * (counts[i] - expected) / expected;
  }
  EXPECT_LT(chi2, 24.32);
}

TEST(PrioritizedReplayTest, SaveLoadIsExact) {
  PrioritizedReplay buffer(6, 4, 0.6, 1e-6);
  for (int k = 0; k < 9; ++k) AddNumbered(buffer, k);
  SetPriorities(buffer, {0.1f, 2.0f, -0.7f, 0.0f, 5.0f, 0.3f});
  BinaryWriter w;
  buffer.Save(w);
  PrioritizedReplay loaded(6, 4, 0.6, 1e-6);
  BinaryReader r(w.buffer(), "replay.bin");
  loaded.Load(r);
  EXPECT_TRUE(r.AtEnd());
  EXPECT_EQ(loaded.position(), buffer.position());
  EXPECT_EQ(loaded.max_priority(), buffer.max_priority());
  // Continue both identically: add, sample, update, sample again.
  AddNumbered(buffer, 9);
  AddNumbered(loaded, 9);
  buffer.set_beta(0.7);
  loaded.set_beta(0.7);
  Pcg64 rng_a(13), rng_b(13);
  ReplayBatch a, b;
  for (int rep = 0; rep < 3; ++rep) {
    buffer.Sample(16, rng_a, &a);
    loaded.Sample(16, rng_b, &b);
    EXPECT_EQ(a.indices, b.indices);
    EXPECT_EQ(a.weights, b.weights);
    EXPECT_EQ(a.obs, b.obs);
    EXPECT_EQ(a.discounts, b.discounts);
    std::vector<float> td(16);
    for (int i = 0; i < 16; ++i) td[i] = a.rewards(i) * 0.1f - 0.3f * i;
    buffer.UpdatePriorities(a.indices, td);
    loaded.UpdatePriorities(b.indices, td);
  }
  BinaryWriter w1, w2;
  buffer.Save(w1);
  loaded.Save(w2);
  EXPECT_EQ(w1.buffer(), w2.buffer());
  // Every truncation is refused and leaves the target untouched; so is
  // another buffer kind's state.
  const std::string& full = w.buffer();
  for (size_t n = 0; n < full.size(); ++n) {
    PrioritizedReplay target(6, 4, 0.6, 1e-6);
    BinaryReader rn(std::string_view(full).substr(0, n), "replay.bin");
    EXPECT_THROW(target.Load(rn), Error) << n;
    EXPECT_EQ(target.size(), 0u);
  }
  UniformReplay uniform(6);
  BinaryReader ru(full, "replay.bin");
  EXPECT_THROW(uniform.Load(ru), Error);
}

TEST(PrioritizedReplayTest, ConstructorRejectsBadSettings) {
  EXPECT_THROW(PrioritizedReplay(0, 4, 0.6, 1e-6), Error);
  EXPECT_THROW(PrioritizedReplay(10, 4, 1.5, 1e-6), Error);
  EXPECT_THROW(PrioritizedReplay(10, 4, 0.6, 0.0), Error);
}

}  // namespace
}  // namespace qpole
