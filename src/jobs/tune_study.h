// Tuned studies: every point tuned on one space file before its runs.
//
// A study whose [study] table names `tune = "SPACE.toml"` (studies/
// study.h) compares its points each at its best: before any of its runs,
// every point is tuned with `qpole tune` on that space (tuning/tune.h),
// with the point's own keys (its variant's keys, its axis values) and the
// study's [set] added to the space's [set], and its runs then use the best
// trial's values. This is the "each variant tuned" design of Jordan et al.
// (2020, "Evaluating the Performance of Reinforcement Learning
// Algorithms"), who count tuning as part of the algorithm: every point gets
// the same search, the same budget and the same tuning seeds.
//
// The space must tune the study's base config (the same file), at the
// study's budget (its last rung's budget equals the budget key's value in
// every point's config), and the study's run seeds must be disjoint from the
// space's tuning seeds, so its runs are the held-out evaluation (the space's
// own heldout_seeds are usually []). The tunings are ordinary tuning
// directories, TUNE_DIR/<point>/ (the variant's name, or the point id), so a
// killed tuned study resumes where it stopped and gives the same bytes.
#ifndef QPOLE_JOBS_TUNE_STUDY_H_
#define QPOLE_JOBS_TUNE_STUDY_H_

#include <filesystem>
#include <string>
#include <vector>

#include "studies/study.h"
#include "tuning/tune.h"

namespace qpole {

struct TunedStudyResult {
  bool stopped = false;               // keep_going stopped a tuning
  // per point, its preset: the best trial ("t007"), or "base, kept over t007"
  // when the held-out seeds kept the base (TuneResult::base_kept)
  std::vector<std::string> best_ids;
  size_t runs_trained = 0, runs_skipped = 0;
  std::vector<std::string> failed;    // "<point>/rung-1/p03-s001: <message>"
};

// The tuning directory of point `point` of a tuned study under `tune_dir`.
std::filesystem::path PointTuneDirectory(const Study& study, size_t point,
                                         const std::filesystem::path& tune_dir);

// The space each point of `study` is tuned on (REQUIRES: study.tune_space()
// non-empty): the study's space file with the study's [set] (less the budget
// key) and the point's keys added to its [set]. Throws Error when the space
// tunes another base config or at another budget, when a run seed of the
// study is a tuning seed, or when a point's space does not load (a point key
// that the space also searches, say).
std::vector<TuneSpace> PointSpaces(const Study& study);

// Tunes every point of `study` (REQUIRES: study.tune_space() non-empty) into
// PointTuneDirectory(study, p, tune_dir) with `options` (its out_dir is
// ignored, list must be false) and sets each point's tuned values
// (Study::SetTunedValues). Throws PointSpaces' errors before anything is
// trained. When stopped, no point's values are set. With write_reports,
// each finished tuning gets its report page (report/tune_report.h).
TunedStudyResult TuneStudyPoints(Study& study, const std::filesystem::path& tune_dir,
                                 const TuneOptions& options, bool write_reports = true);

}  // namespace qpole

#endif  // QPOLE_JOBS_TUNE_STUDY_H_
