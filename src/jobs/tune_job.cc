#include "jobs/tune_job.h"

#include <optional>

#include "core/error.h"
#include "report/tune_report.h"

namespace qpole {

TuneOutcome Tune(const TuneRequest& r, FrontEnd front_end) {
  if (r.out.empty()) {
    throw Error(OptionName(front_end, "out") + " is required: the tuning directory");
  }
  TuneOutcome outcome{
      TuneSpace::Load(r.space, {}, r.trials > 0 ? std::optional<size_t>(r.trials) : std::nullopt),
      TuneResult()};
  TuneOptions opt;
  opt.out_dir = r.out;
  static_cast<Execution&>(opt) = r;
  opt.list = r.list;
  opt.program = r.program;
  outcome.result = RunTune(outcome.space, opt);
  if (!outcome.result.stopped) WriteTuneReport(outcome.space, outcome.result, r.out);
  return outcome;
}

}  // namespace qpole
