// One training run from config to run directory.
//
// A run directory holds:
//   config.toml         the fully resolved config (written first; a resume
//                       that changes a budget or output key rewrites it)
//   config.start.toml   the resolved config as the run started: what a
//                       resume compares against, so that an edited
//                       config.toml cannot change what is being learned
//   episodes.csv        one row per training episode
//   checkpoint.bin      everything needed to evaluate and to resume
//   eval.csv, targets.csv  the algorithm's own logs, when it keeps them
//   learning_curve.*    the report's Figure 2 (rolling mean/max/min, and the
//                       periodic greedy evaluations of eval.csv when there
//                       are any), PNG, SVG, its gnuplot script and its CSV
//   summary.json        final metrics; written last, so a directory without
//                       it holds an unfinished run. "eval" is the greedy
//                       evaluation of the run's result (PolicyChoice::kKept,
//                       its "network" says "best" or "final"); "eval_final"
//                       that of the last network when the result is another;
//                       "eval_shift", with eval.shift_episodes > 0, that of
//                       the same network on ShiftedEvalEnv (run_config.h),
//                       with the shifted env's length, masspole, force_mag
//                       and gravity
// Every file is written atomically. A config error is found before the
// directory is created.
//
// A training run refuses env.max_episode_steps = 0 (range >= 1): budgets,
// checkpoints and Ctrl-C are looked at between episodes, so every episode
// must end. A run stopped by Ctrl-C therefore records whole episodes only.
#ifndef QPOLE_RUN_RUN_H_
#define QPOLE_RUN_RUN_H_

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rl/policy.h"
#include "rl/trainer.h"
#include "run/run_config.h"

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
  // How the message of a stopped run says to continue it: the CLI's option,
  // or the Python call (python/src).
  std::string resume_hint = "--resume";
};

struct RunResult {
  std::filesystem::path dir;
  int64_t episodes = 0;
  int64_t total_steps = 0;
  bool finished = false;  // false when stopped early (checkpoint written)
  double wall_seconds = 0;
  // The final greedy evaluation of the run's result, when eval.episodes > 0
  // and the run finished, and which network that was ("best" or "final").
  std::optional<EvalResult> eval;
  std::string eval_network;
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

// How messages name a run's greedy policy: `which` (Policy::which() or
// RunResult::eval_network, "best" or "final") and what it acts from, e.g.
// "final Q-table" (tabular) or "best network" (the DQN family).
std::string DescribePolicy(const RunConfig& config, const std::string& which);

// Trains and writes the run directory. `bound` must be finalized. Throws
// Error when out_dir already holds a run (unless resuming it) or cannot be
// written, and when resuming with a config that differs from the run's in a
// key that is not resume-safe (CheckResumable; config.toml is then rewritten
// with the new budget and output keys).
RunResult TrainRun(const BoundRunConfig& bound, const RunOptions& options);

// Reads a run directory's config.toml into `bound`, applies each "key=value"
// of `overrides`, and finalizes it.
void LoadRunConfig(const std::filesystem::path& run_dir, BoundRunConfig& bound,
                   const std::vector<std::string>& overrides = {});

// A periodic greedy evaluation during training (a row of eval.csv).
struct GreedyEvalPoint {
  double episodes = 0;  // training episodes done when it ran
  double mean = 0, std = 0;
};

// Parses eval.csv text (header with "episodes", "eval_mean" and "eval_std"
// columns; every cell a whole number, std::from_chars). Throws Error naming
// `file`, the row and the column when malformed.
std::vector<GreedyEvalPoint> ParseEvalCsv(const std::string& csv,
                                          const std::string& file = "eval.csv");

// A data row of episodes.csv as --resume reads it back.
struct EpisodeRow {
  std::string text;  // the row as written, with its newline
  double ret = 0;    // column 2, "return"
  int64_t total_steps = 0;  // column 7, "total_steps"
};

// The first `count` data rows of episodes.csv text `csv` (fewer if it has
// fewer). Throws Error naming `file`, the row and the column for a row with
// fewer than 7 cells or a return / total_steps cell that is not a number.
std::vector<EpisodeRow> ParseEpisodeRows(const std::string& csv, size_t count,
                                         const std::string& file);

// The report's Figure 2 for one run: rolling mean, max and min of the return
// over `window` episodes, and the periodic greedy evaluations (mean, with
// error bars of one std) at the episode each ran after, when there are any.
void WriteLearningCurve(const std::vector<double>& returns, int64_t window,
                        const std::string& title,
                        const std::filesystem::path& dir,
                        const std::vector<GreedyEvalPoint>& evals = {});

}  // namespace qpole

#endif  // QPOLE_RUN_RUN_H_
