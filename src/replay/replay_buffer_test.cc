#include "replay/replay_buffer.h"

#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <set>
#include <vector>

#include "core/error.h"

namespace qpole {
namespace {

// Transition k has obs = (k, k+0.25, k+0.5, k+0.75), next_obs = -obs,
// action k % 2, reward 1 + k, terminated when k % 3 == 0.
void AddNumbered(ReplayBuffer& buffer, int k) {
  const float f = static_cast<float>(k);
  const std::array<float, 4> obs = {f, f + 0.25f, f + 0.5f, f + 0.75f};
  const std::array<float, 4> next = {-obs[0], -obs[1], -obs[2], -obs[3]};
  buffer.Add(obs, k % 2, 1.0f + f, next, k % 3 == 0);
}

// Checks that column i of `batch` is one complete numbered transition and
// returns its number.
int CheckColumn(const ReplayBatch& batch, int i) {
  const int k = static_cast<int>(batch.obs(0, i));
  const float f = static_cast<float>(k);
  EXPECT_EQ(batch.obs(1, i), f + 0.25f);
  EXPECT_EQ(batch.obs(3, i), f + 0.75f);
  for (int d = 0; d < 4; ++d) EXPECT_EQ(batch.next_obs(d, i), -batch.obs(d, i));
  EXPECT_EQ(batch.actions[i], k % 2);
  EXPECT_EQ(batch.rewards(i), 1.0f + f);
  EXPECT_EQ(batch.terminated(i), k % 3 == 0 ? 1.0f : 0.0f);
  EXPECT_EQ(batch.weights(i), 1.0f);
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
    bad.Put<uint32_t>(1);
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

}  // namespace
}  // namespace qpole
