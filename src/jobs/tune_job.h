// The tune job: `qpole tune` and Python's qpole.tune(). Random search with
// successive halving, then the held-out check (tuning/tune.h).
#ifndef QPOLE_JOBS_TUNE_JOB_H_
#define QPOLE_JOBS_TUNE_JOB_H_

#include <cstddef>
#include <filesystem>
#include <string>

#include "tuning/tune.h"
#include "jobs/job.h"

namespace qpole {

struct TuneRequest : Execution {
  std::filesystem::path space;  // the space file (TOML)
  std::filesystem::path out;    // the tuning directory; REQUIRED
  // Configs to draw instead of the space's tune.trials (0: the space's); on
  // an existing tuning, more than it has adds trials to it.
  size_t trials = 0;
  // Train nothing: the next study's unfinished runs as --list lines, each
  // with the command that runs it, `program` naming the binary.
  bool list = false;
  std::string program = "qpole";
};

struct TuneOutcome {
  TuneSpace space;  // as loaded (with `trials` applied)
  TuneResult result;
};

// Loads the space (every trial's config checked), tunes into `out` and,
// once every run has finished, writes the tuning's report page
// (report/tune_report.h).
// Throws Error for an empty `out` (naming it in `front_end`'s words) and as
// TuneSpace::Load and RunTune do, before any run.
TuneOutcome Tune(const TuneRequest& request, FrontEnd front_end);

}  // namespace qpole

#endif  // QPOLE_JOBS_TUNE_JOB_H_
