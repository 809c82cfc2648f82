// The plan of `--decide` (seeds chosen by the data) and the file that keeps
// it: a study directory run look by look holds decide.json, the plan (first
// look, cap, alpha and the seeds of every look), written before each look is
// judged and the same bytes however often the run was interrupted. `qpole
// report` reads it to judge the study's claims look by look; a directory
// without it was run at fixed seeds. The look loop itself is jobs/decide.h.
#ifndef QPOLE_VERDICTS_DECIDE_PLAN_H_
#define QPOLE_VERDICTS_DECIDE_PLAN_H_

#include <cstddef>
#include <filesystem>
#include <optional>

#include "verdicts/sequential.h"

namespace qpole {

// The first look's seeds per point when --decide is given no --seeds.
inline constexpr size_t kDefaultFirstSeeds = 10;
// The default cap on seeds per point of --decide, and the largest allowed
// (run ids keep three digits of seed index below it: studies/study.h).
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
// jobs/decide.h DecideSweep and SetDecideLooks call it before anything runs.
void CheckDecidePlan(const std::filesystem::path& study_dir, const LookPlan& plan);

}  // namespace qpole

#endif  // QPOLE_VERDICTS_DECIDE_PLAN_H_
