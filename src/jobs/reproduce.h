// Reproducing the seed report: every study of a directory of study files
// (configs/studies/), each swept into its own study directory of one
// reproduction directory.
//
// A reproduction directory holds:
//   reproduce.json      what was run: format, quick, seeds, the command, and
//                       per study its name, file and directory (relative);
//                       deterministic for a given command
//   timing.json         wall time of the last reproduction that trained runs,
//                       in total and per study (not deterministic, so kept
//                       apart)
//   <study name>/       a study directory (studies/sweep.h)
//   report.html         written by the report (report/study_report.h)
//
// Rerunning the same reproduction skips every finished run (RunSweep is
// resumable), so an interrupted reproduction continues where it stopped.
#ifndef QPOLE_JOBS_REPRODUCE_H_
#define QPOLE_JOBS_REPRODUCE_H_

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "run/progress.h"
#include "studies/study.h"
#include "studies/sweep.h"

namespace qpole {

// The study files (*.toml) directly in `dir`, sorted by file name. Throws
// Error when `dir` is not a directory or holds no study file.
std::vector<std::filesystem::path> ListStudyFiles(const std::filesystem::path& dir);

struct ReproduceOptions : Execution {
  std::filesystem::path studies_dir;  // study files; REQUIRES: non-empty
  std::filesystem::path out_dir;      // the reproduction directory; REQUIRES: non-empty
  // Seeds per point for every study; 0: each study's own count (quick_seeds
  // with `quick`).
  int64_t seeds = 10;
  bool quick = false;    // each study's [quick] settings and quick_seeds
  // Only the studies with these names (empty: all). An unknown name is an
  // error.
  std::vector<std::string> only;
  // The command line recorded in reproduce.json (display only).
  std::string command;
  // Seeds chosen by the data (--decide): non-empty, each study runs look by
  // look at these seeds per point (RunSweepLooks), going on to the next look
  // only while undecided(study directory) is true; `seeds` is then looks[0].
  // reproduce.json records the looks.
  std::vector<size_t> looks;
  std::function<bool(const std::filesystem::path&)> undecided;
  // Called with the studies that will run once they are loaded, before
  // anything runs or is written; it throws Error to refuse them (the report
  // checks its claims against them: report/study_report.h SetClaimsCheck).
  std::function<void(const std::vector<Study>&)> check_studies;
};

// The options `qpole reproduce` and Python's qpole.reproduce() start from,
// so that both mean the same by their defaults: `out` empty gives
// runs/reproduce (runs/reproduce-quick with `quick`); `studies` empty gives
// configs/studies via ResolveProjectPath; `seeds` <= 0 gives 10 (each study's
// quick_seeds with `quick`). The caller sets jobs, only, progress, command
// and keep_going.
ReproduceOptions DefaultReproduceOptions(const std::string& out, const std::string& studies,
                                         bool quick, int64_t seeds);

struct StudyOutcome {
  std::string name;
  std::filesystem::path file;  // the study file
  std::filesystem::path dir;   // its study directory
  size_t points = 0;
  size_t seeds = 0;  // seeds per point of its last look
  SweepResult sweep;
};

struct ReproduceResult {
  std::vector<StudyOutcome> studies;  // in the order they ran
  bool stopped = false;               // keep_going returned false
  // "<study>/<run>: <message>" for every run stopped by a numerical fault.
  std::vector<std::string> failed;
  double wall_seconds = 0;
};

// Loads and validates every study first (so a bad study file fails before
// any run), checks that no two share a name, then sweeps each (in file name
// order) into out_dir/<study name>/ and aggregates it, and writes
// reproduce.json and (when it trained runs and was not stopped) timing.json. Throws Error for a bad study file, a
// duplicate study name, an unknown name in `only`, whatever check_studies
// throws, an out_dir that is not
// empty and holds no reproduce.json (nothing is written then), a study
// directory of another study, or an I/O error. Runs stopped by numerical
// faults do not stop the reproduction: they are listed in `failed`.
ReproduceResult RunReproduction(const ReproduceOptions& options);

// Makes the reproduction `options` refuse, once its studies are loaded and
// before anything runs or is written, a claim of `claims_file` that does not
// fit the study it names (CheckClaimsFitStudy on each study's
// PlannedStudyData), so that a typo in a claim fails before hours of runs,
// not as "not measured" after them. Throws Error now as LoadClaims does.
// `qpole reproduce` and Python's qpole.reproduce() call it.
void SetClaimsCheck(ReproduceOptions& options, const std::filesystem::path& claims_file);

}  // namespace qpole

#endif  // QPOLE_JOBS_REPRODUCE_H_
