// Tabular Q-learning on a discretised CartPole, as in the seed report
// (section IV): Watkins & Dayan (1992), Q(S,A) += alpha (R + gamma max_a
// Q(S',a) - Q(S,A)), with epsilon-greedy exploration decaying linearly per
// episode and a penalty reward for early failure.
#ifndef QPOLE_TABULAR_Q_LEARNING_H_
#define QPOLE_TABULAR_Q_LEARNING_H_

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "rl/policy.h"
#include "rl/trainer.h"
#include "config/schema.h"
#include "core/random.h"
#include "env/cartpole.h"
#include "tabular/discretiser.h"

namespace qpole {

// Defaults are the report's values.
struct TabularConfig {
  int64_t episodes = 10000;      // training episodes
  double alpha = 0.1;            // learning rate
  double gamma = 0.95;           // discount factor
  double epsilon_start = 1.0;    // exploration rate of the first episode
  double epsilon_decay = 0.0002; // subtracted after every episode
  double epsilon_min = 0.25;     // floor of the exploration rate
  std::vector<int64_t> bins = {20, 50, 20, 50};
  // Bounds of the binned range per dimension: position and angle from the
  // observation space (float32 4.8 and 24 degrees), velocities +-10.
  std::vector<double> lows = {-4.800000190734863, -10.0, -0.41887903213500977, -10.0};
  std::vector<double> highs = {4.800000190734863, 10.0, 0.41887903213500977, 10.0};
  double q_init_low = 0.0;       // Q-table initialised uniform in
  double q_init_high = 1.0;      //   [q_init_low, q_init_high)
  // When an episode terminates (not truncates) after fewer than
  // penalty_threshold steps, the reward of its last step is replaced by
  // `penalty`; 0 disables the penalty. With Gymnasium's default reward (1 per
  // step) the length is the report's "return below 200"; counting steps makes
  // it mean the same with sutton_barto_reward, whose returns are never
  // positive.
  double penalty = -300.0;
  double penalty_threshold = 200.0;
};

// Binds every field to "tabular.<name>" keys, with ranges and cross-field
// checks.
void Describe(TabularConfig& config, Schema& schema);

// epsilon of episode e (0-based): max(epsilon_min, epsilon_start - decay * e).
double TabularEpsilon(const TabularConfig& config, int64_t episode);

// The TD target: R + gamma * max_a Q(S', a), without the bootstrap term when
// the transition terminated. Truncated transitions bootstrap.
inline double TabularTarget(double reward, double gamma, double max_next_q,
                            bool terminated) {
  return terminated ? reward : reward + gamma * max_next_q;
}

// The reward the agent learns from: `penalty` replaces the reward of a step
// that terminated the episode when `episode_length` (steps, including that
// one) is below penalty_threshold. penalty_threshold = 0 disables it, in both
// reward schemes.
inline double ShapedReward(const TabularConfig& c, double reward,
                           bool terminated, int64_t episode_length) {
  const bool enabled = c.penalty_threshold > 0;
  return enabled && terminated &&
                 static_cast<double>(episode_length) < c.penalty_threshold
             ? c.penalty
             : reward;
}

// A Q-table with its discretiser: the learned greedy policy.
class QTable {
 public:
  QTable(const TabularConfig& config);
  int64_t Cell(const Observation& obs) const { return disc_.Index(obs); }
  double* row(int64_t cell) { return &q_[cell * 2]; }
  const double* row(int64_t cell) const { return &q_[cell * 2]; }
  // argmax_a Q(cell, a), ties to action 0 (numpy.argmax).
  int Greedy(int64_t cell) const { return row(cell)[1] > row(cell)[0] ? 1 : 0; }
  std::vector<double>& values() { return q_; }
  const std::vector<double>& values() const { return q_; }
  const Discretiser& discretiser() const { return disc_; }

 private:
  Discretiser disc_;
  std::vector<double> q_;
};

class TabularTrainer : public Trainer {
 public:
  // A fresh run. Streams: table from Stream::kTableInit, exploration from
  // kExploration, the environment's first reset(seed) seed is the first
  // output of kEnvReset; later resets continue the env's generator.
  TabularTrainer(const TabularConfig& config, const CartPoleConfig& env_config,
                 uint64_t seed);
  // Continues the run saved in `checkpoint` (same config and seed).
  static std::unique_ptr<TabularTrainer> Resume(
      const TabularConfig& config, const CartPoleConfig& env_config,
      uint64_t seed, const std::filesystem::path& checkpoint);

  std::vector<std::string> ExtraColumns() const override;
  bool Finished() const override { return episodes_done_ >= config_.episodes; }
  double Progress() const override;
  EpisodeStats RunEpisode() override;
  int64_t episodes_done() const override { return episodes_done_; }
  int64_t total_steps() const override { return total_steps_; }
  int GreedyAction(const Observation& obs) override {
    return table_.Greedy(table_.Cell(obs));
  }
  void SaveCheckpoint(const std::filesystem::path& path) const override;
  std::string Describe() const override;

  const QTable& table() const { return table_; }

 private:
  TabularConfig config_;
  CartPole env_;
  QTable table_;
  Pcg64 explore_;
  uint64_t env_seed_;
  int64_t episodes_done_ = 0;
  int64_t total_steps_ = 0;
};

// Loads the greedy policy of a tabular checkpoint. Throws Error when the file
// is missing, truncated or corrupt.
QTable LoadTabularPolicy(const std::filesystem::path& checkpoint);
// The same as a Policy (a tabular run keeps its final table).
std::unique_ptr<Policy> LoadTabularGreedyPolicy(const std::filesystem::path& checkpoint);

}  // namespace qpole

#endif  // QPOLE_TABULAR_Q_LEARNING_H_
