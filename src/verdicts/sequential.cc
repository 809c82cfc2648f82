#include "verdicts/sequential.h"

#include <cstdio>
#include <string>
#include <utility>

#include "core/error.h"

namespace qpole {

LookPlan DoublingLookPlan(size_t first, size_t max_seeds, double alpha) {
  QPOLE_CHECK_GE(first, size_t{1});
  QPOLE_CHECK_LE(first, max_seeds);
  QPOLE_CHECK(alpha > 0 && alpha < 1);
  LookPlan plan;
  plan.alpha = alpha;
  for (size_t n = first; n < max_seeds; n *= 2) plan.seeds.push_back(n);
  plan.seeds.push_back(max_seeds);
  const double last = static_cast<double>(max_seeds);
  double spent = 0;
  for (size_t k = 0; k < plan.seeds.size(); ++k) {
    const double now = k + 1 == plan.seeds.size()
                           ? alpha
                           : PocockTypeSpending(alpha, static_cast<double>(plan.seeds[k]) / last);
    plan.levels.push_back(now - spent);
    spent = now;
  }
  return plan;
}

LookPlan FixedSeedPlan(size_t seeds, double alpha) {
  LookPlan plan;
  plan.alpha = alpha;
  plan.seeds = {seeds};
  plan.levels = {alpha};
  return plan;
}

std::string DescribePlan(const LookPlan& plan) {
  if (plan.seeds.size() <= 1) {
    return "fixed seeds: one look at the seeds run, each verdict at level " +
           FormatShort(plan.alpha) + " (not chosen by the data)";
  }
  std::string looks, levels;
  for (size_t k = 0; k < plan.seeds.size(); ++k) {
    looks += (k ? ", " : "") + std::to_string(plan.seeds[k]);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", plan.levels[k]);
    levels += (k ? ", " : "") + std::string(buf);
  }
  return "seeds chosen by the data: looks at " + looks +
         " seeds per point; a study gets the next look's seeds only while one of its claims "
         "is undecided; each look judges at its share of alpha = " + FormatShort(plan.alpha) +
         " spent by Lan and DeMets (1983)'s Pocock-type function alpha ln(1 + (e - 1) t) "
         "(levels " + levels + "), so by Bonferroni's inequality over the looks each kind of "
         "wrong verdict has probability at most " + FormatShort(plan.alpha);
}

size_t StudySeeds(const StudyData& study) {
  if (!study.study.is_object() || !study.study.contains("seeds") ||
      !study.study.at("seeds").is_number_unsigned()) {
    return 0;
  }
  return study.study.at("seeds").get<size_t>();
}

Finding JudgeSequential(const LookPlan& plan, size_t looks_available,
                        const std::function<Finding(size_t look)>& judge_at) {
  const size_t looks = plan.seeds.size();
  QPOLE_CHECK_GE(looks, size_t{2});
  QPOLE_CHECK_EQ(plan.levels.size(), looks);
  QPOLE_CHECK(looks_available >= 1 && looks_available <= looks);
  Finding last;
  for (size_t k = 0; k < looks_available; ++k) {
    Finding f = judge_at(k);
    f.look = k + 1;
    f.looks = looks;
    if (f.verdict != Verdict::kInconclusive) return f;
    last = std::move(f);
    if (k + 1 < looks) last.seeds_needed.reset();
  }
  return last;
}

Finding JudgeClaimSequential(const Claim& claim, size_t claim_index, const StudyData* study,
                             const std::vector<std::string>& point_labels,
                             const LookPlan& plan) {
  QPOLE_CHECK(!plan.seeds.empty());
  QPOLE_CHECK_EQ(plan.seeds.size(), plan.levels.size());
  if (plan.seeds.size() == 1) {
    return JudgeClaim(claim, claim_index, study, point_labels, SIZE_MAX, plan.levels[0], 0);
  }
  size_t available = 1;
  if (study) {
    const size_t have = StudySeeds(*study);
    while (available < plan.seeds.size() && have >= plan.seeds[available]) ++available;
  }
  return JudgeSequential(plan, available, [&](size_t k) {
    return JudgeClaim(claim, claim_index, study, point_labels, plan.seeds[k], plan.levels[k], k);
  });
}

}  // namespace qpole
