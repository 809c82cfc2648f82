// The reproduce job: `qpole reproduce` and Python's qpole.reproduce(). Every
// study of a directory of study files (jobs/reproduce.h), at fixed seeds or
// chosen by the data (jobs/decide.h), then the report.
#ifndef QPOLE_JOBS_REPRODUCE_JOB_H_
#define QPOLE_JOBS_REPRODUCE_JOB_H_

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "jobs/job.h"
#include "jobs/reproduce.h"
#include "report/study_report.h"

namespace qpole {

struct ReproduceRequest : Execution {
  // The reproduction directory; empty: runs/reproduce (runs/reproduce-quick
  // with `quick`).
  std::filesystem::path out;
  std::filesystem::path studies;  // study files; empty: the project's configs/studies
  // Seeds per point; 0: 10 (with `quick`, each study's quick_seeds); with
  // `decide`, the first look's (0: kDefaultFirstSeeds).
  size_t seeds = 0;
  bool quick = false;             // each study's [quick] settings
  std::vector<std::string> only;  // only these studies (by name); empty: all
  std::filesystem::path claims;   // the claims; empty: the project's configs/claims.toml
  bool decide = false;            // seeds chosen by the data, up to max_seeds
  size_t max_seeds = 0;           // with decide; 0: kDefaultMaxSeeds
  bool report = true;             // write report.html once every study has run
  std::string command;            // recorded in reproduce.json (display only)
};

struct ReproduceOutcome {
  std::filesystem::path dir;  // the reproduction directory
  ReproduceResult run;
  std::optional<ReportResult> report;  // with report, when not stopped
};

// Checks the request, resolves the claims and (with report or decide)
// refuses a claim that does not fit its study, all before anything runs;
// then runs every study and writes the report. Throws Error for max_seeds
// without decide (in `front_end`'s words) and as RunReproduction,
// SetDecideLooks, LoadClaims and WriteReport do.
ReproduceOutcome Reproduce(const ReproduceRequest& request, FrontEnd front_end);

}  // namespace qpole

#endif  // QPOLE_JOBS_REPRODUCE_JOB_H_
