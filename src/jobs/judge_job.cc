#include "jobs/judge_job.h"

namespace qpole {

JudgeOutcome Judge(const JudgeRequest& request) {
  JudgeOutcome outcome = JudgeValues(request);
  if (!request.out.empty()) WriteJudgeReport(outcome, request.out);
  return outcome;
}

}  // namespace qpole
