#include "jobs/train_job.h"

#include "core/error.h"
#include "run/run_config.h"

namespace qpole {
namespace fs = std::filesystem;

namespace {

// The request's checks, in front_end's words, before anything is read.
void CheckTrainRequest(const TrainRequest& r, FrontEnd front_end) {
  const bool cli = front_end == FrontEnd::kCli;
  if (!r.resume.empty() && (!r.config.empty() || !r.out.empty())) {
    throw Error(OptionName(front_end, "resume") +
                " takes the run directory's own config.toml; do not give " +
                (cli ? "CONFIG or --out" : "config") + " with it (" +
                OptionName(front_end, "set") +
                " may change its budget and output keys, see 'qpole keys')");
  }
  if (r.resume.empty() && r.config.empty()) {
    throw Error(std::string("train needs a ") + (cli ? "CONFIG" : "config") + " file (or " +
                (cli ? "--resume RUN_DIR" : "resume=RUN_DIR") + ")");
  }
  if (r.seed && *r.seed < 0) {
    throw Error(OptionName(front_end, "seed") + " = " + std::to_string(*r.seed) +
                ", must be >= 0");
  }
}

}  // namespace

TrainOutcome Train(const TrainRequest& request, FrontEnd front_end) {
  CheckTrainRequest(request, front_end);
  std::vector<std::string> sets = request.sets;
  if (request.seed) sets.push_back("run.seed=" + std::to_string(*request.seed));
  BoundRunConfig bound;
  RunOptions opt;
  if (!request.resume.empty()) {
    opt.out_dir = request.resume;
    opt.resume = true;
    LoadRunConfig(opt.out_dir, bound, sets);
  } else {
    bound.Load(request.config, sets);
    opt.out_dir = !request.out.empty()
                      ? request.out
                      : fs::path("runs") / (request.config.stem().string() + "-seed" +
                                            std::to_string(bound.config().seed));
  }
  opt.progress = request.progress;
  opt.keep_going = request.keep_going;
  if (request.resume_hint) opt.resume_hint = request.resume_hint(opt.out_dir);
  TrainOutcome outcome;
  outcome.run = TrainRun(bound, opt);
  outcome.policy = DescribePolicy(bound.config(), outcome.run.eval_network);
  outcome.figures = bound.config().output.figures;
  return outcome;
}

}  // namespace qpole
