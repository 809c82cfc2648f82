// What every learning algorithm offers the run loop (run/run.h):
// episodes one at a time, a greedy policy, and a checkpoint. Algorithms see
// only CartPole's interface; the run loop sees only this one.
#ifndef QPOLE_RL_TRAINER_H_
#define QPOLE_RL_TRAINER_H_

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "env/cartpole.h"

namespace qpole {

// One training episode as written to episodes.csv.
struct EpisodeStats {
  int64_t episode = 0;      // 0-based index
  double ret = 0.0;         // sum of the environment's rewards (no shaping)
  int64_t length = 0;       // steps taken
  double epsilon = 0.0;     // exploration rate used during the episode
  bool terminated = false;
  bool truncated = false;
  int64_t total_steps = 0;  // environment steps since the run began
  std::vector<double> extra;  // values for Trainer::ExtraColumns()
  // Training stopped inside this episode (an early stop at an evaluation,
  // dqn.stop_at_eval_return): its steps were taken and trained on, but it
  // did not end, so it is no episode: episodes_done() does not count it and
  // the run loop writes no episodes.csv row for it.
  bool unfinished = false;
};

class Trainer {
 public:
  virtual ~Trainer() = default;

  // Names of the algorithm-specific columns of episodes.csv.
  virtual std::vector<std::string> ExtraColumns() const = 0;
  // True once the training budget is spent.
  virtual bool Finished() const = 0;
  // Fraction of the budget spent, in [0, 1] (for progress and ETA).
  virtual double Progress() const = 0;
  // Runs one training episode, or the part of one up to the step where
  // training stops early (then `unfinished` is set and Finished() is true).
  // REQUIRES: !Finished().
  virtual EpisodeStats RunEpisode() = 0;
  virtual int64_t episodes_done() const = 0;
  virtual int64_t total_steps() const = 0;
  // The greedy action of the current policy.
  virtual int GreedyAction(const Observation& obs) = 0;
  // Writes everything needed to evaluate the policy and to resume training.
  virtual void SaveCheckpoint(const std::filesystem::path& path) const = 0;
  // A human-readable description printed when training starts (e.g. the
  // network summary); may be empty.
  virtual std::string Describe() const { return ""; }
  // Logs the algorithm keeps besides episodes.csv, as (file name, contents),
  // written into the run directory with every checkpoint (e.g. eval.csv).
  virtual std::vector<std::pair<std::string, std::string>> LogFiles() const {
    return {};
  }
  // Whether the run kept a best-evaluated policy apart from the final one,
  // and its greedy action.
  virtual bool HasBestPolicy() const { return false; }
  // Algorithm-specific final metrics for summary.json, as (name, value).
  virtual std::vector<std::pair<std::string, double>> SummaryMetrics() {
    return {};
  }
  virtual int BestGreedyAction(const Observation& obs) { return GreedyAction(obs); }
};

struct EvalResult {
  int64_t episodes = 0;
  double mean = 0, std = 0, min = 0, max = 0;  // of episode returns
  std::vector<double> returns;
};

// Runs `episodes` greedy episodes on a CartPole with `config`: the first
// reset is reset(seed=seed), later ones continue its generator (Gymnasium's
// idiom). std is the population standard deviation (numpy's np.std), as
// Stable-Baselines3's evaluate_policy reports it.
EvalResult EvaluatePolicy(const std::function<int(const Observation&)>& policy,
                          const CartPoleConfig& config, int64_t episodes,
                          uint64_t seed);

}  // namespace qpole

#endif  // QPOLE_RL_TRAINER_H_
