// The report's animation of a trained agent: for a DQN-family study, the
// best run's kept policy (the run's result: the best-evaluated network when
// it kept one) playing one greedy episode, as an inline canvas animation
// (render/animation.h HtmlAnimationFragment) with play and pause.
#ifndef QPOLE_REPORT_ANIMATION_H_
#define QPOLE_REPORT_ANIMATION_H_

#include <optional>
#include <string>

#include "studies/study_data.h"

namespace qpole {

// The id ("p01-s003") of the study's best finished run: the highest greedy
// evaluation mean (summary.json eval.mean), else the highest
// final_avg_return; ties to the first in run order. nullopt when the study
// has no finished run or is not DQN-family (run.algo = "tabular").
std::optional<std::string> BestDqnRun(const StudyData& study);

// An HTML section (heading, a sentence saying which run and policy, and the
// animation) for the study's best run; "" when BestDqnRun has none, and a
// note saying why when the run cannot be loaded or retrained.
// The policy comes from the run's checkpoint.bin; a sweep that deleted it
// has the run retrained (runs are deterministic: the same config and seed
// give the same networks) in a temporary directory, removed afterwards.
// `id` makes the element ids unique in the page.
std::string BestRunAnimationHtml(const StudyData& study, const std::string& id);

}  // namespace qpole

#endif  // QPOLE_REPORT_ANIMATION_H_
