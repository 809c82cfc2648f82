// One training run from config to run directory.
//
// A run directory holds:
//   config.toml         the fully resolved config (written first)
//   episodes.csv        one row per training episode
//   checkpoint.bin      everything needed to evaluate and to resume
//   eval.csv, targets.csv  the algorithm's own logs, when it keeps them
//   learning_curve.*    the report's Figure 2 (rolling mean/max/min), PNG,
//                       SVG, its gnuplot script and the CSV behind it
//   summary.json        final metrics; written last, so a directory without
//                       it holds an unfinished run
// Every file is written atomically. A config error is found before the
// directory is created.
#ifndef QPOLE_EXPERIMENT_RUN_H_
#define QPOLE_EXPERIMENT_RUN_H_

#include <filesystem>
#include <memory>
#include <string>

#include "rl/policy.h"
#include "rl/trainer.h"
#include "experiment/run_config.h"

namespace qpole {

struct RunOptions {
  std::filesystem::path out_dir;
  bool progress = true;  // progress display on stderr
  bool resume = false;   // continue the unfinished run in out_dir
  // Write checkpoint.bin when the run finishes (a stopped run always writes
  // one). Sweeps that do not keep checkpoints skip the write.
  bool final_checkpoint = true;
  // Called after every episode with the run's state; returning false stops
  // the run after writing a checkpoint (Ctrl-C).
  bool (*keep_going)() = nullptr;
};

struct RunResult {
  std::filesystem::path dir;
  int64_t episodes = 0;
  int64_t total_steps = 0;
  bool finished = false;  // false when stopped early (checkpoint written)
  double wall_seconds = 0;
};

// Creates the learner that `config.algo` names, for a fresh run.
std::unique_ptr<Trainer> MakeTrainer(const RunConfig& config);
// Recreates the learner of an unfinished run from its checkpoint.
std::unique_ptr<Trainer> ResumeTrainer(const RunConfig& config,
                                       const std::filesystem::path& checkpoint);
// The greedy policy saved in a run directory's checkpoint: by default the
// run's result (the best-evaluated networks where the run kept them, DQN with
// dqn.eval_every), or the final one.
std::unique_ptr<Policy> LoadPolicy(const RunConfig& config,
                                   const std::filesystem::path& checkpoint,
                                   PolicyChoice choice = PolicyChoice::kKept);

// Trains and writes the run directory. `bound` must be finalized. Throws
// Error when out_dir already holds a run (unless resuming it) or cannot be
// written.
RunResult TrainRun(const BoundRunConfig& bound, const RunOptions& options);

// Reads a run directory's config.toml into `bound` (finalized).
void LoadRunConfig(const std::filesystem::path& run_dir, BoundRunConfig& bound);

// The report's Figure 2 for one run: rolling mean, max and min of the return
// over `window` episodes.
void WriteLearningCurve(const std::vector<double>& returns, int64_t window,
                        const std::string& title,
                        const std::filesystem::path& dir);

}  // namespace qpole

#endif  // QPOLE_EXPERIMENT_RUN_H_
