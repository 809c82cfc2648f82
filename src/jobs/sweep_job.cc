#include "jobs/sweep_job.h"

#include "core/error.h"
#include "studies/study.h"
#include "jobs/decide.h"
#include "jobs/report_job.h"
#include "verdicts/decide_plan.h"

namespace qpole {
namespace fs = std::filesystem;

namespace {

void CheckSweepRequest(const SweepRequest& r, FrontEnd front_end) {
  const auto opt = [&](const char* name) { return OptionName(front_end, name); };
  if (r.list && r.index) throw Error("give " + opt("list") + " or " + opt("index") + ", not both");
  if (!r.decide && (r.max_seeds > 0 || !r.claims.empty())) {
    throw Error(opt(r.max_seeds > 0 ? "max_seeds" : "claims") + " is given without " +
                FlagName(front_end, "decide"));
  }
  if (r.decide && (r.list || r.index)) {
    throw Error(FlagName(front_end, "decide") + " chooses its runs look by look; it cannot be "
                "combined with " + opt(r.list ? "list" : "index") + " (run a fixed number of "
                "seeds with " + opt("seeds") + " for that)");
  }
}

// --decide: the looks, then the study's report.
void DecideAndReport(const Study& study, const SweepRequest& r, const SweepOptions& opt,
                     SweepOutcome& outcome) {
  ReportOptions ro = ProjectReportOptions("", r.claims.string());
  const LooksResult looks =
      DecideSweep(study, opt, r.seeds > 0 ? r.seeds : kDefaultFirstSeeds,
                  r.max_seeds > 0 ? r.max_seeds : kDefaultMaxSeeds, ro.claims);
  outcome.sweep = looks.sweep;
  outcome.seeds = looks.seeds;
  outcome.looks_run = looks.looks_run;
  if (looks.sweep.stopped) return;
  ro.progress = r.progress;
  outcome.report = AggregateAndReport(opt.out_dir, ro);
}

}  // namespace

SweepOutcome Sweep(const SweepRequest& r, FrontEnd front_end) {
  CheckSweepRequest(r, front_end);
  StudyOptions so;
  so.quick = r.quick;
  // With decide the looks set the seeds; the study is loaded for its name,
  // points and claims check only.
  so.seeds = r.decide ? 0 : static_cast<int64_t>(r.seeds);
  const Study study = Study::Load(r.study, so);
  SweepOutcome outcome;
  outcome.name = study.name();
  outcome.points = study.points().size();
  outcome.seeds = study.seeds();
  outcome.dir = r.out.empty() ? DefaultStudyDir(study) : r.out;
  if (r.list) {
    outcome.listed = ListRuns(study, outcome.dir, r.program);
    return outcome;
  }
  SweepOptions opt;
  opt.out_dir = outcome.dir;
  static_cast<Execution&>(opt) = r;
  opt.index = r.index;
  if (r.decide) {
    DecideAndReport(study, r, opt, outcome);
  } else {
    outcome.sweep = RunSweep(study, opt);
  }
  return outcome;
}

}  // namespace qpole
