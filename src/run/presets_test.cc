// Every shipped config parses and validates, and the tuned Double DQN preset
// and the Rainbow preset solve CartPole-v1.
#include <gtest/gtest.h>

#include <filesystem>

#include "agents/dqn.h"
#include "run/run_config.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

const fs::path kConfigs = fs::path(QPOLE_SOURCE_DIR) / "configs";

TEST(Presets, EveryConfigLoads) {
  int n = 0;
  for (const char* dir : {"seed", "base", "tuned", "peers"}) {
    // configs/base/round2/ too: the second-round bases of the tunings.
    for (const auto& entry : fs::recursive_directory_iterator(kConfigs / dir)) {
      if (!entry.is_regular_file()) continue;
      BoundRunConfig bound;
      EXPECT_NO_THROW(bound.Load(entry.path(), {})) << entry.path();
      ++n;
    }
  }
  EXPECT_GE(n, 19);  // seed 3, base 5 and round2 4, tuned 6, peers 1
}

TEST(Presets, SeedPresetsHoldTheReportsValues) {
  BoundRunConfig dqn;
  dqn.Load(kConfigs / "seed" / "dqn.toml", {});
  const DqnConfig& c = dqn.config().dqn;
  EXPECT_EQ(c.buffer_size, 5000);
  EXPECT_EQ(c.batch_size, 64);
  EXPECT_EQ(c.hidden, (std::vector<int64_t>{24, 24}));
  EXPECT_EQ(c.learning_rate, 0.001);
  EXPECT_EQ(c.gamma, 0.95);
  EXPECT_EQ(c.episodes, 180);
  EXPECT_EQ(c.loss, "mse");
  BoundRunConfig ddqn;
  ddqn.Load(kConfigs / "seed" / "ddqn.toml", {});
  EXPECT_EQ(ddqn.config().dqn.double_q, "symmetric");
  BoundRunConfig tab;
  tab.Load(kConfigs / "seed" / "tabular.toml", {});
  EXPECT_EQ(tab.config().tabular.bins, (std::vector<int64_t>{20, 50, 20, 50}));
  EXPECT_EQ(tab.config().tabular.epsilon_decay, 0.0002);
}

// configs/peers/rlzoo_dqn.toml: rl-baselines3-zoo's hyperparams/dqn.yml,
// CartPole-v1, with SB3 DQN's defaults (the file's header cites them).
TEST(Presets, RlZooPeerHoldsRlZoosValues) {
  BoundRunConfig bound;
  bound.Load(kConfigs / "peers" / "rlzoo_dqn.toml", {});
  const DqnConfig& c = bound.config().dqn;
  EXPECT_EQ(c.total_steps, 50000);
  EXPECT_EQ(c.learning_rate, 2.3e-3);
  EXPECT_EQ(c.lr_schedule, "constant");
  EXPECT_EQ(c.batch_size, 64);
  EXPECT_EQ(c.buffer_size, 100000);
  EXPECT_EQ(c.learning_starts, 1000);
  EXPECT_EQ(c.gamma, 0.99);
  EXPECT_EQ(c.target, "hard");
  EXPECT_EQ(c.target_update_interval, 10);
  EXPECT_EQ(c.train_freq, 256);
  EXPECT_EQ(c.gradient_steps, 128);
  EXPECT_EQ(c.epsilon_schedule, "linear");
  EXPECT_EQ(c.epsilon_start, 1.0);
  EXPECT_EQ(c.exploration_fraction, 0.16);
  EXPECT_EQ(c.epsilon_min, 0.04);
  EXPECT_EQ(c.hidden, (std::vector<int64_t>{256, 256}));
  // SB3's defaults.
  EXPECT_EQ(c.loss, "huber");
  EXPECT_EQ(c.loss_normalization, "mean");
  EXPECT_EQ(c.optimizer, "adam");
  EXPECT_EQ(c.adam_mode, "pytorch");
  EXPECT_EQ(c.adam_epsilon, 1e-8);
  EXPECT_EQ(c.max_grad_norm, 10.0);
  EXPECT_EQ(c.init, "torch_default");
  EXPECT_EQ(c.double_q, "none");
  EXPECT_FALSE(c.truncation_as_terminal);
  // The evaluation of configs/tuned/dqn.toml, so that the results compare.
  BoundRunConfig tuned;
  tuned.Load(kConfigs / "tuned" / "dqn.toml", {});
  const RunConfig& t = tuned.config();
  EXPECT_EQ(c.eval_every, t.dqn.eval_every);
  EXPECT_EQ(c.eval_episodes, t.dqn.eval_episodes);
  EXPECT_EQ(c.eval_seed, t.dqn.eval_seed);
  EXPECT_EQ(c.stop_at_eval_return, t.dqn.stop_at_eval_return);
  EXPECT_EQ(bound.config().eval.episodes, t.eval.episodes);
  EXPECT_EQ(bound.config().eval.seed, t.eval.seed);
  EXPECT_EQ(bound.config().eval.max_episode_steps, t.eval.max_episode_steps);
}

// How many of the fixed seeds 0-4 a tuned preset solves: greedy mean >= 475
// over 100 episodes (CartPole-v1, the run's eval seed) of the network kept
// by periodic evaluation. No retries.
int SolvedOfFiveSeeds(const std::string& preset, std::string* results) {
  BoundRunConfig bound;
  bound.Load(kConfigs / "tuned" / preset, {});
  const RunConfig& rc = bound.config();
  int solved = 0;
  for (uint64_t seed = 0; seed < 5; ++seed) {
    DqnTrainer t(rc.dqn, rc.env, seed);
    while (!t.Finished()) t.RunEpisode();
    CartPoleConfig eval_env = rc.env;
    eval_env.max_episode_steps = rc.eval.max_episode_steps;
    EvalResult r = EvaluatePolicy(
        [&](const Observation& o) { return t.BestGreedyAction(o); }, eval_env, 100,
        static_cast<uint64_t>(rc.eval.seed));
    *results += " " + std::to_string(r.mean);
    if (r.mean >= 475.0) ++solved;
  }
  return solved;
}

// Issue 3's learning test: the tuned Double DQN preset (its tuning kept the
// hand-made values; it trains the whole budget).
TEST(Presets, TunedDoubleDqnSolvesCartPoleInFourOfFiveSeeds) {
  std::string results;
  EXPECT_GE(SolvedOfFiveSeeds("ddqn.toml", &results), 4)
      << "greedy means over 100 episodes:" << results;
}

// Issue 7's learning test: the Rainbow preset (all six components), the
// best.toml of configs/tune/rainbow.toml, which trains its whole 50,000
// steps and keeps its best-evaluated network. Its hand-made base, stopped
// at the first 500-point evaluation, kept 500 on all five seeds 0-4 (8.7 k,
// 11.2 k, 10.5 k, 10.6 k, 11.5 k env steps). No retries.
TEST(Presets, TunedRainbowSolvesCartPoleInFourOfFiveSeeds) {
  std::string results;
  EXPECT_GE(SolvedOfFiveSeeds("rainbow.toml", &results), 4)
      << "greedy means over 100 episodes:" << results;
}

}  // namespace
}  // namespace qpole
