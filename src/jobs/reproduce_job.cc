#include "jobs/reproduce_job.h"

#include "core/error.h"
#include "jobs/decide.h"
#include "jobs/report_job.h"

namespace qpole {

ReproduceOutcome Reproduce(const ReproduceRequest& r, FrontEnd front_end) {
  if (r.max_seeds > 0 && !r.decide) {
    throw Error(OptionName(front_end, "max_seeds") + " is given without " +
                FlagName(front_end, "decide"));
  }
  ReproduceOptions o = DefaultReproduceOptions(r.out.string(), r.studies.string(), r.quick,
                                               static_cast<int64_t>(r.seeds));
  static_cast<Execution&>(o) = r;
  o.only = r.only;
  o.command = r.command;
  // The claims resolve, and are checked against the studies, before any run.
  ReportOptions ro = ProjectReportOptions("", r.claims.string());
  if (r.report || r.decide) SetClaimsCheck(o, ro.claims);
  if (r.decide) {
    SetDecideLooks(o, static_cast<int64_t>(r.seeds), static_cast<int64_t>(r.max_seeds),
                   ro.claims);
  }
  ReproduceOutcome outcome;
  outcome.dir = o.out_dir;
  outcome.run = RunReproduction(o);
  if (!outcome.run.stopped && r.report) {
    ro.progress = r.progress;
    outcome.report = AggregateAndReport(o.out_dir, ro);
  }
  return outcome;
}

}  // namespace qpole
