// The sweep job: `qpole sweep` and Python's qpole.sweep(). A study's runs at
// fixed seeds, or, with `decide`, at seeds chosen by the data (jobs/decide.h)
// followed by the study's report.
#ifndef QPOLE_JOBS_SWEEP_JOB_H_
#define QPOLE_JOBS_SWEEP_JOB_H_

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "run/progress.h"
#include "studies/sweep.h"
#include "jobs/job.h"
#include "report/study_report.h"

namespace qpole {

struct SweepRequest : Execution {
  std::filesystem::path study;  // the study file (TOML)
  // The study directory; empty: runs/<study name>[-quick] (DefaultStudyDir).
  std::filesystem::path out;
  // Seeds per point; 0: the study's own (quick_seeds with `quick`); with
  // `decide`, the first look's (0: kDefaultFirstSeeds).
  size_t seeds = 0;
  bool quick = false;    // the study's [quick] settings and quick_seeds
  // Run nothing: list the runs (ListRuns), each with the command that runs
  // only it, `program` naming the binary.
  bool list = false;
  std::string program = "qpole";
  std::optional<size_t> index;  // run only this run; no aggregate
  // Seeds chosen by the data: look by look up to `max_seeds` (0:
  // kDefaultMaxSeeds) while a claim of `claims` (empty: the project's
  // configs/claims.toml) about the study is undecided; then its report.
  bool decide = false;
  size_t max_seeds = 0;
  std::filesystem::path claims;
};

struct SweepOutcome {
  std::string name;       // the study's
  size_t points = 0;
  size_t seeds = 0;       // seeds per point (with decide: of the last look run)
  std::filesystem::path dir;
  std::vector<std::string> listed;  // with list: one JSON line per run
  SweepResult sweep;      // with decide: summed over the looks
  size_t looks_run = 0;   // with decide
  // With decide, once every look has run: the report written into `dir`.
  std::optional<ReportResult> report;
};

// Checks the request (option combinations, in `front_end`'s words), loads
// the study, and lists, sweeps, or decides and reports. Throws Error for
// list with index, max_seeds or claims without decide, decide with list or
// index, and as Study::Load, RunSweep, DecideSweep and WriteReport do, before
// any run for everything but a write error. Runs stopped by a numerical
// fault are in sweep.failed (see ThrowIfRunsFailed).
SweepOutcome Sweep(const SweepRequest& request, FrontEnd front_end);

}  // namespace qpole

#endif  // QPOLE_JOBS_SWEEP_JOB_H_
