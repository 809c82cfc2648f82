#include "tabular/q_learning.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/error_testing.h"
#include "core/io.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  // The process id keeps concurrent test processes apart.
  fs::path p = fs::temp_directory_path() /
               ("qpole_tabular_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

TEST(TabularEpsilon, LinearDecayToFloor) {
  TabularConfig c;
  EXPECT_EQ(TabularEpsilon(c, 0), 1.0);
  EXPECT_DOUBLE_EQ(TabularEpsilon(c, 1000), 0.8);
  EXPECT_DOUBLE_EQ(TabularEpsilon(c, 3749), 1.0 - 0.0002 * 3749);
  EXPECT_EQ(TabularEpsilon(c, 3750), 0.25);
  EXPECT_EQ(TabularEpsilon(c, 9999), 0.25);
}

TEST(TabularTarget, TerminalNotBootstrappedTruncatedIs) {
  EXPECT_EQ(TabularTarget(1.0, 0.95, 10.0, /*terminated=*/true), 1.0);
  EXPECT_EQ(TabularTarget(1.0, 0.95, 10.0, /*terminated=*/false), 1.0 + 0.95 * 10.0);
}

TEST(ShapedReward, PenaltyOnlyForEarlyTermination) {
  TabularConfig c;
  EXPECT_EQ(ShapedReward(c, 1.0, true, 199), -300.0);
  EXPECT_EQ(ShapedReward(c, 1.0, true, 200), 1.0);
  EXPECT_EQ(ShapedReward(c, 1.0, false, 10), 1.0);  // truncation or mid-episode
  c.penalty_threshold = 0;
  EXPECT_EQ(ShapedReward(c, 1.0, true, 5), 1.0);
}

// Sutton & Barto's reward is 0 per step and -1 on termination, so a return
// is never positive: the penalty must follow the episode's length, and
// penalty_threshold = 0 must disable it there too.
TEST(ShapedReward, SuttonBartoRewardPenalisedByLengthAndDisabledByZero) {
  TabularConfig c;
  EXPECT_EQ(ShapedReward(c, -1.0, true, 150), -300.0);
  EXPECT_EQ(ShapedReward(c, -1.0, true, 250), -1.0);
  c.penalty_threshold = 0;
  EXPECT_EQ(ShapedReward(c, -1.0, true, 1), -1.0);

  // Through training: shaped return equals the env's return when disabled.
  c.episodes = 20;
  CartPoleConfig ec;
  ec.sutton_barto_reward = true;
  TabularTrainer t(c, ec, 5);
  int terminated = 0;
  while (!t.Finished()) {
    const EpisodeStats st = t.RunEpisode();
    terminated += st.terminated;
    EXPECT_EQ(st.extra[0], st.ret) << "episode " << st.episode;
  }
  EXPECT_GT(terminated, 0);
}

// A Q-table driven to inf stops training with a numerical fault (the CLI's
// exit 3), like DQN, instead of learning on from inf/NaN.
TEST(TabularTrainer, NonFiniteQValueIsANumericalFault) {
  TabularConfig c;
  c.episodes = 10;
  c.q_init_low = c.q_init_high = 1e308;
  c.penalty = -1e308;  // penalty - q overflows to -inf
  TabularTrainer t(c, {}, 1);
  try {
    while (!t.Finished()) t.RunEpisode();
    ADD_FAILURE() << "no numerical fault";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("became -inf"), std::string::npos)
        << e.what();
  }
}

// Replays the first steps of a training run by hand: the same streams, the
// same environment, one Q update computed here and compared bit for bit.
TEST(TabularTrainer, FirstUpdateMatchesHandComputation) {
  TabularConfig c;
  c.episodes = 1;
  CartPoleConfig ec;
  const uint64_t seed = 7;
  TabularTrainer t(c, ec, seed);

  QTable ref(c);
  Pcg64 init = MakeStream(seed, Stream::kTableInit);
  for (double& q : ref.values()) q = init.Uniform(0.0, 1.0);
  ASSERT_EQ(ref.values(), t.table().values());

  Pcg64 explore = MakeStream(seed, Stream::kExploration);
  CartPole env(ec);
  Observation obs = env.Reset(MakeStream(seed, Stream::kEnvReset).NextUint64());
  int64_t s = ref.Cell(obs);
  // epsilon is 1 in episode 0: every action is random.
  ASSERT_LT(explore.NextDouble(), 1.0);
  int a = static_cast<int>(explore.UniformInt(2));
  StepResult step = env.Step(a);
  int64_t s2 = ref.Cell(step.obs);
  double q = ref.row(s)[a];
  double expected = q + 0.1 * (1.0 + 0.95 * std::max(ref.row(s2)[0], ref.row(s2)[1]) - q);

  // Run the episode; the first update must have written `expected` unless the
  // same (cell, action) was updated again later in the episode.
  EpisodeStats st = t.RunEpisode();
  ASSERT_GT(st.length, 1);
  EXPECT_EQ(st.epsilon, 1.0);
  // Replay the whole episode by hand to check every update.
  int64_t cell = s;
  double ret = 1.0;
  int64_t len = 1;
  double reward = ShapedReward(c, step.reward, step.terminated, len);
  ref.row(cell)[a] += 0.1 * (TabularTarget(reward, 0.95,
      std::max(ref.row(s2)[0], ref.row(s2)[1]), step.terminated) - ref.row(cell)[a]);
  EXPECT_EQ(ref.row(s)[a], expected);
  cell = s2;
  while (!step.terminated && !step.truncated) {
    explore.NextDouble();
    a = static_cast<int>(explore.UniformInt(2));
    step = env.Step(a);
    ret += step.reward;
    ++len;
    int64_t n = ref.Cell(step.obs);
    reward = ShapedReward(c, step.reward, step.terminated, len);
    double* row = ref.row(cell);
    row[a] += 0.1 * (TabularTarget(reward, 0.95,
        std::max(ref.row(n)[0], ref.row(n)[1]), step.terminated) - row[a]);
    cell = n;
  }
  EXPECT_EQ(ret, st.ret);
  EXPECT_TRUE(step.terminated);
  EXPECT_EQ(st.extra[0], st.ret - 1.0 - 300.0);  // last reward replaced
  EXPECT_EQ(ref.values(), t.table().values());
}

TEST(TabularTrainer, SameSeedSameTableDifferentSeedDiffers) {
  TabularConfig c;
  c.episodes = 50;
  TabularTrainer a(c, {}, 3), b(c, {}, 3), d(c, {}, 4);
  while (!a.Finished()) {
    EpisodeStats x = a.RunEpisode(), y = b.RunEpisode();
    d.RunEpisode();
    EXPECT_EQ(x.ret, y.ret);
  }
  EXPECT_EQ(a.table().values(), b.table().values());
  EXPECT_NE(a.table().values(), d.table().values());
}

TEST(TabularTrainer, CheckpointRoundTripAndResumeIsExact) {
  fs::path dir = TempDir("resume");
  TabularConfig c;
  c.episodes = 60;
  TabularTrainer full(c, {}, 11);
  std::vector<double> returns;
  while (!full.Finished()) returns.push_back(full.RunEpisode().ret);

  TabularTrainer first(c, {}, 11);
  for (int i = 0; i < 25; ++i) first.RunEpisode();
  first.SaveCheckpoint(dir / "ckpt.bin");
  auto resumed = TabularTrainer::Resume(c, {}, 11, dir / "ckpt.bin");
  EXPECT_EQ(resumed->episodes_done(), 25);
  for (int i = 25; i < 60; ++i) EXPECT_EQ(resumed->RunEpisode().ret, returns[i]) << i;
  EXPECT_EQ(resumed->table().values(), full.table().values());

  QTable policy = LoadTabularPolicy(dir / "ckpt.bin");
  EXPECT_EQ(policy.values(), first.table().values());
}

TEST(TabularTrainer, CorruptCheckpointIsDetected) {
  fs::path dir = TempDir("corrupt");
  TabularConfig c;
  c.bins = {3, 3, 3, 3};
  c.episodes = 2;
  TabularTrainer t(c, {}, 1);
  t.RunEpisode();
  t.SaveCheckpoint(dir / "ckpt.bin");
  std::string data = ReadFile(dir / "ckpt.bin");

  std::string flipped = data;
  flipped[data.size() / 2] ^= 0x10;
  WriteFileAtomic(dir / "flipped.bin", flipped);
  std::string msg = ErrorOf([&] { LoadTabularPolicy(dir / "flipped.bin"); });
  ASSERT_FALSE(msg.empty()) << "flipped byte not detected";
  EXPECT_NE(msg.find("checksum"), std::string::npos) << msg;
  WriteFileAtomic(dir / "short.bin", data.substr(0, data.size() - 9));
  msg = ErrorOf([&] { LoadTabularPolicy(dir / "short.bin"); });
  ASSERT_FALSE(msg.empty()) << "truncation not detected";
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  EXPECT_THROW(LoadTabularPolicy(dir / "missing.bin"), Error);
}

TEST(TabularConfig, CrossFieldChecksNameTheKeys) {
  TabularConfig c;
  Schema s;
  Describe(c, s);
  s.SetAssignment("tabular.lows=[0, -10, -0.4, -10]");
  s.SetAssignment("tabular.highs=[0, 10, 0.4, 10]");
  const std::string msg = ErrorOf([&] { s.Validate(); });
  ASSERT_FALSE(msg.empty());
  EXPECT_NE(msg.find("tabular.lows"), std::string::npos);
  EXPECT_THROW(s.SetAssignment("tabular.alpha=0"), Error);
  EXPECT_THROW(s.SetAssignment("tabular.gamma=1.5"), Error);
  EXPECT_THROW(s.SetAssignment("tabular.bins=[20, 0, 20, 50]"), Error);
  EXPECT_THROW(s.SetAssignment("tabular.episodes=0"), Error);
  EXPECT_THROW(s.SetAssignment("tabular.penalty_threshold=-1"), Error);
}

}  // namespace
}  // namespace qpole

namespace qpole {
namespace {

// The report's preset with a fixed seed learns: its 100-episode average
// return reaches 195 within 4,500 episodes. Measured (seed 0 at episode 3,570;
// seeds 1-4 between 3,320 and 3,690); a random policy averages about 22.
TEST(TabularLearning, ReportPresetReaches195Within4500Episodes) {
  TabularConfig c;
  c.episodes = 4500;
  CartPoleConfig env;
  env.max_episode_steps = 10000;  // configs/seed/tabular.toml
  TabularTrainer t(c, env, 0);
  std::vector<double> returns;
  double best = 0, sum = 0;
  while (!t.Finished()) {
    returns.push_back(t.RunEpisode().ret);
    sum += returns.back();
    if (returns.size() > 100) sum -= returns[returns.size() - 101];
    if (returns.size() >= 100) best = std::max(best, sum / 100);
  }
  EXPECT_GE(best, 195.0);
}

}  // namespace
}  // namespace qpole
