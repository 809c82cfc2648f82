// The train job: `qpole train` and Python's qpole.train(). One run directory
// from a config file and overrides, or an unfinished run continued.
#ifndef QPOLE_JOBS_TRAIN_JOB_H_
#define QPOLE_JOBS_TRAIN_JOB_H_

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "run/run.h"
#include "jobs/job.h"

namespace qpole {

struct TrainRequest {
  std::filesystem::path config;   // the config file (TOML); empty with `resume`
  std::vector<std::string> sets;  // "key=value" overrides, applied in order
  std::optional<int64_t> seed;    // run.seed, applied after `sets`
  // The run directory to create; empty: runs/<config stem>-seed<run.seed>.
  std::filesystem::path out;
  // The unfinished run to continue (its own config.toml, with `sets` allowed
  // to change only budget and output keys); empty: a new run.
  std::filesystem::path resume;
  bool progress = true;            // the progress display on stderr
  bool (*keep_going)() = nullptr;  // as RunOptions::keep_going
  // How a stopped run's message says to continue it (RunOptions::
  // resume_hint), given the run directory; empty: the CLI's "--resume".
  std::function<std::string(const std::filesystem::path&)> resume_hint;
};

struct TrainOutcome {
  RunResult run;
  std::string policy;    // DescribePolicy of the evaluated network, for messages
  bool figures = false;  // output.figures: the run wrote learning_curve.png
};

// Checks the request, loads the config (or the run's, with resume) and trains
// (TrainRun). Throws Error naming the option, in `front_end`'s words, for a
// config given with resume, out given with resume, no config without resume
// or a negative seed, and as BoundRunConfig::Load, LoadRunConfig and
// TrainRun do; nothing is written before the config is checked.
TrainOutcome Train(const TrainRequest& request, FrontEnd front_end);

}  // namespace qpole

#endif  // QPOLE_JOBS_TRAIN_JOB_H_
