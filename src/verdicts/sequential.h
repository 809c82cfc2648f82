// Seeds chosen by the data (--decide): a group-sequential plan of looks and
// the look-by-look judgement of a claim, each look's verdict that of
// verdicts/findings.h at the look's share of alpha.
#ifndef QPOLE_VERDICTS_SEQUENTIAL_H_
#define QPOLE_VERDICTS_SEQUENTIAL_H_

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "studies/study_data.h"
#include "verdicts/claims.h"
#include "verdicts/findings.h"

namespace qpole {

// A group-sequential plan: the seeds per point at each planned look, and the
// level of each look. Each look's tests are made at that look's increment of
// the alpha spent by Lan and DeMets (1983)'s Pocock-type spending function
// alpha(t) = alpha ln(1 + (e - 1) t), t = seeds / the last look's seeds; by
// Bonferroni's inequality over the looks, the chance of any wrong decision
// of a kind is then at most alpha over all looks, whatever the correlation
// between them (conservative: the exact boundaries integrate the joint
// normal law of the looks' statistics, which a bootstrap does not give).
struct LookPlan {
  std::vector<size_t> seeds;   // increasing; the last is the cap
  std::vector<double> levels;  // per look, summing to alpha
  double alpha = kFamilyAlpha;
};

// Looks at first, 2 first, 4 first, ... while below max_seeds, then
// max_seeds. REQUIRES: 1 <= first <= max_seeds, 0 < alpha < 1.
LookPlan DoublingLookPlan(size_t first, size_t max_seeds, double alpha = kFamilyAlpha);
// One look at `seeds` at level alpha: the fixed-seed judgement.
LookPlan FixedSeedPlan(size_t seeds, double alpha = kFamilyAlpha);
// The rule as one sentence for the report.
std::string DescribePlan(const LookPlan& plan);

// The look-by-look rule on any judgement: judge_at(k) judges look k (0-based)
// on the runs with seed index < plan.seeds[k] at level plan.levels[k]; the
// first verdict that is not inconclusive is returned, with look = k + 1 and
// looks = plan.seeds.size(). Only the first `looks_available` looks are
// judged; seeds_needed is kept only from the last planned look.
// REQUIRES: plan.seeds.size() > 1, 1 <= looks_available <= plan.seeds.size().
Finding JudgeSequential(const LookPlan& plan, size_t looks_available,
                        const std::function<Finding(size_t look)>& judge_at);

// Judges `claim` look by look: at look k on the runs with seed index <
// plan.seeds[k] at plan.levels[k], and stops at the first verdict that is
// not inconclusive (its `look` says which). Looks whose seeds the study does
// not have yet (study.json's "seeds" below plan.seeds[k]) are not judged:
// the result is then the last judged look's, inconclusive. Inconclusive at
// the last planned look gets seeds_needed. With a one-look plan this is
// JudgeClaim at that level.
Finding JudgeClaimSequential(const Claim& claim, size_t claim_index, const StudyData* study,
                             const std::vector<std::string>& point_labels,
                             const LookPlan& plan);

// Seeds per point a study has: study.json's "seeds" (0 when absent).
size_t StudySeeds(const StudyData& study);

}  // namespace qpole

#endif  // QPOLE_VERDICTS_SEQUENTIAL_H_
