#include "cli/judge_commands.h"

#include <cstdio>

#include "verdicts/decide_plan.h"
#include "jobs/judge_job.h"

namespace qpole {

JudgeCommands::JudgeCommands(CLI::App& app) {
  judge_ = app.add_subcommand(
      "judge", "judge claims on runs given as numbers (a CSV of point,seed,<metric>...), "
               "e.g. per-seed results of Stable-Baselines3 or CleanRL");
  judge_->add_option("values", values_,
                     "VALUES.csv: header point,seed,<metric>[,<metric>...], one row per run")
      ->required();
  judge_->add_option("--claims", claims_,
                     "the claims (claims.toml's format; points as { variant = \"NAME\" }, NAME "
                     "a value of the point column; `study` may be left out)")
      ->required();
  judge_->add_flag("--decide", decide_,
                   "judge at the planned looks of --decide (--seeds, doubling up to "
                   "--max-seeds) on the first seeds of each point, stopping at the first "
                   "decided look, as 'qpole sweep --decide' would have with these runs");
  judge_->add_option("--seeds", seeds_, "with --decide: the first look's seeds (default 10)")
      ->check(CLI::PositiveNumber);
  judge_->add_option("--max-seeds", max_seeds_,
                     "with --decide: the cap on seeds per point (default " +
                         std::to_string(kDefaultMaxSeeds) + ")")
      ->check(CLI::PositiveNumber);
  judge_->add_flag("--json", json_, "print findings.json to stdout");
  judge_->add_option("--out", out_, "write DIR/findings.json and DIR/report.html");
  judge_->footer(
      "\nA cell is a finite number; in a censored metric (episodes_to_195, ...) inf for a\n"
      "run that never reached it; in any other, diverged for a run whose metric is not\n"
      "finite (rank claims count it as the worst run). See docs/statistics.md.");
}

std::optional<int> JudgeCommands::RunIfSelected() {
  if (*judge_) return Judge();
  return std::nullopt;
}

int JudgeCommands::Judge() {
  JudgeRequest request;
  request.values = values_;
  request.claims = claims_;
  request.decide = decide_;
  if (seeds_ > 0) request.seeds = static_cast<size_t>(seeds_);
  if (max_seeds_ > 0) request.max_seeds = static_cast<size_t>(max_seeds_);
  request.out = out_;
  const JudgeOutcome o = qpole::Judge(request);
  if (json_) {
    std::printf("%s\n", JudgeFindingsJson(o).dump(2).c_str());
    return 0;
  }
  size_t counts[5] = {0, 0, 0, 0, 0};
  for (const Finding& f : o.findings) ++counts[static_cast<int>(f.verdict)];
  std::printf("judge: %s: %zu point(s), %zu run(s); %zu claims: %zu hold, %zu do not hold, "
              "%zu no meaningful difference, %zu inconclusive, %zu not measured\n",
              o.values.c_str(), o.study.points.size(), o.study.runs_finished, o.claims.size(),
              counts[0], counts[1], counts[2], counts[3], counts[4]);
  for (size_t i = 0; i < o.claims.size(); ++i) {
    const Finding& f = o.findings[i];
    std::string seeds = std::to_string(f.seeds) + " seeds per point";
    if (f.looks > 0) {
      seeds += ", look " + std::to_string(f.look) + " of " + std::to_string(f.looks);
      if (f.verdict == Verdict::kInconclusive && f.look < f.looks) {
        seeds += "; a --decide sweep would go on to " + std::to_string(o.plan.seeds[f.look]) +
                 " seeds, which the values lack";
      }
    }
    std::printf("  %s: %s (%s)\n", o.claims[i].id.c_str(), VerdictName(f.verdict).c_str(),
                f.verdict == Verdict::kNotMeasured ? f.reason.c_str() : seeds.c_str());
  }
  if (!out_.empty()) std::printf("  report: %s/report.html, findings: %s/findings.json\n",
                                 out_.c_str(), out_.c_str());
  return 0;
}

}  // namespace qpole
