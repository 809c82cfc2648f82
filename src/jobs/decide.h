// Seeds chosen by the data: `qpole sweep --decide` and `qpole reproduce
// --decide` run a study look by look (studies/sweep.h RunSweepLooks) and
// add seeds only while one of its claims is undecided, judged by the
// group-sequential rule of verdicts/sequential.h (LookPlan) under the plan of
// verdicts/decide_plan.h, which each study directory keeps in decide.json.
#ifndef QPOLE_JOBS_DECIDE_H_
#define QPOLE_JOBS_DECIDE_H_

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "studies/study.h"
#include "studies/sweep.h"
#include "jobs/reproduce.h"
#include "verdicts/claims.h"
#include "verdicts/decide_plan.h"
#include "verdicts/sequential.h"

namespace qpole {

// The check RunSweepLooks calls after each look of a study: writes the plan
// to the study directory's decide.json, loads the directory and returns true
// while some claim about that study (claims whose `study` is its name) is
// inconclusive under JudgeClaimSequential with seeds still to come (the last
// look judged is below the cap). A study without claims is decided at its
// first look.
std::function<bool(const std::filesystem::path&)> UndecidedCheck(std::vector<Claim> claims,
                                                                 LookPlan plan);

// `qpole sweep --decide` (and Python's qpole.sweep(decide=True)): runs
// `study` look by look (RunSweepLooks) under DecidePlan(first, max_seeds), adding
// seeds while one of the claims of `claims_file` about it is undecided.
// Throws Error as DecidePlan, CheckDecidePlan, LoadClaims and
// CheckClaimsFitStudy do, and naming the file and the study when no claim
// there is about it (nothing to decide), all before anything runs.
LooksResult DecideSweep(const Study& study, const SweepOptions& options, size_t first,
                        size_t max_seeds, const std::filesystem::path& claims_file);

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

#endif  // QPOLE_JOBS_DECIDE_H_
