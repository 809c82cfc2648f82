// Seeds chosen by the data: `qpole sweep --decide` and `qpole reproduce
// --decide` run a study look by look (experiment/sweep.h RunSweepLooks) and
// add seeds only while one of its claims is undecided, judged by the
// group-sequential rule of report/findings.h (LookPlan).
//
// A study directory run this way holds decide.json: the plan (first look,
// cap, alpha and the seeds of every look), written before each look is
// judged and the same bytes however often the run was interrupted. `qpole
// report` reads it to judge the study's claims look by look; a directory
// without it was run at fixed seeds.
#ifndef QPOLE_REPORT_DECIDE_H_
#define QPOLE_REPORT_DECIDE_H_

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "experiment/reproduce.h"
#include "experiment/study.h"
#include "experiment/sweep.h"
#include "stats/claims.h"
#include "stats/sequential.h"

namespace qpole {

// The default cap on seeds per point of --decide, and the largest allowed
// (run ids keep three digits of seed index below it: experiment/study.h).
inline constexpr size_t kDefaultMaxSeeds = 320;
inline constexpr size_t kMaxDecideSeeds = 1000;

// The plan of --decide with `first` seeds at the first look and `max_seeds`
// as the cap (DoublingLookPlan). Throws Error naming the option when first is
// 0, max_seeds < first or > kMaxDecideSeeds, or first < kMinRunsForVerdict
// (no look could decide).
LookPlan DecidePlan(size_t first, size_t max_seeds);

// decide.json of a study directory: nullopt when there is none (fixed
// seeds). Throws Error naming the file when it is malformed.
std::optional<LookPlan> ReadDecidePlan(const std::filesystem::path& study_dir);
void WriteDecidePlan(const std::filesystem::path& study_dir, const LookPlan& plan);

// The plan is set before the data: throws Error naming both plans (and the
// options that give the recorded one) when `study_dir` holds a decide.json
// whose looks or alpha differ from `plan`'s. Judging the same runs again at
// another cap would re-spend alpha at new levels and void the error rates.
// DecideSweep and SetDecideLooks call it before anything runs.
void CheckDecidePlan(const std::filesystem::path& study_dir, const LookPlan& plan);

// The check RunSweepLooks calls after each look of a study: writes the plan
// to the study directory's decide.json, loads the directory and returns true
// while some claim about that study (claims whose `study` is its name) is
// inconclusive under JudgeClaimSequential with seeds still to come (the last
// look judged is below the cap). A study without claims is decided at its
// first look.
std::function<bool(const std::filesystem::path&)> UndecidedCheck(std::vector<Claim> claims,
                                                                 LookPlan plan);

// `qpole sweep --decide` (and Python's qpole.sweep(decide=True)): runs
// `study` look by look (RunSweepLooks with `study_options`, which must match
// the ones it was loaded with) under DecidePlan(first, max_seeds), adding
// seeds while one of the claims of `claims_file` about it is undecided.
// Throws Error as DecidePlan, CheckDecidePlan, LoadClaims and
// CheckClaimsFitStudy do, and naming the file and the study when no claim
// there is about it (nothing to decide), all before anything runs.
LooksResult DecideSweep(const Study& study, const StudyOptions& study_options,
                        const SweepOptions& options, size_t first, size_t max_seeds,
                        const std::filesystem::path& claims_file);

// `qpole reproduce --decide` (and Python's qpole.reproduce(decide=True)):
// sets options.looks and options.undecided so that every study starts at
// `seeds` per point (10 when <= 0) and doubles them while one of the claims
// of `claims_file` about it is undecided, up to `max_seeds` (<= 0:
// kDefaultMaxSeeds). Throws Error as DecidePlan and LoadClaims do, and as
// CheckDecidePlan for each study directory of options.out_dir that will run
// (options.only) with another plan.
void SetDecideLooks(ReproduceOptions& options, int64_t seeds, int64_t max_seeds,
                    const std::filesystem::path& claims_file);

}  // namespace qpole

#endif  // QPOLE_REPORT_DECIDE_H_
