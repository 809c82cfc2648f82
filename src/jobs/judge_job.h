// The judge job: `qpole judge`. Claims judged on runs qpole did not make,
// given as numbers (report/judge_values.h), and with request.out their
// findings.json and report.html.
#ifndef QPOLE_JOBS_JUDGE_JOB_H_
#define QPOLE_JOBS_JUDGE_JOB_H_

#include "report/judge_values.h"

namespace qpole {

// JudgeValues, then WriteJudgeReport into request.out when it is given.
// Throws Error as they do, before anything is written.
JudgeOutcome Judge(const JudgeRequest& request);

}  // namespace qpole

#endif  // QPOLE_JOBS_JUDGE_JOB_H_
