#include "cli/sweep_commands.h"

#include <cstdio>
#include <filesystem>

#include "cli/interrupt.h"
#include "studies/aggregate.h"
#include "run/progress.h"
#include "verdicts/decide_plan.h"

namespace qpole {
namespace fs = std::filesystem;

SweepCommands::SweepCommands(CLI::App& app) : app_(&app) {
  sweep_ = app.add_subcommand(
      "sweep", "run a study: every (grid point, seed) run, in parallel, resumable");
  sweep_->add_option("study", study_, "study file (TOML), e.g. configs/studies/tabular_alpha.toml")
      ->required();
  sweep_->add_option("--out", out_, "study directory (default runs/<study name>[-quick])");
  sweep_->add_option("--jobs,-j", request_.jobs, "runs in parallel (default: all cores)")
      ->check(CLI::PositiveNumber);
  sweep_->add_option("--seeds", seeds_, "seeds per point instead of the study's")
      ->check(CLI::PositiveNumber);
  sweep_->add_flag("--quick", request_.quick, "apply the study's [quick] overrides and quick_seeds");
  sweep_->add_flag("--list", request_.list,
                   "print one JSON line per run (id, point, seed, the command that runs "
                   "only it) and run nothing");
  sweep_->add_option("--index", index_, "run only run I (see --list); no aggregate")
      ->check(CLI::NonNegativeNumber);
  sweep_->add_flag("--decide", request_.decide,
                   "choose the seeds by the data: run --seeds (default 10) per point, then "
                   "double them at planned looks while a claim about the study is undecided, "
                   "up to --max-seeds; then judge the claims (report.html in the study "
                   "directory)");
  sweep_->add_option("--max-seeds", max_seeds_,
                     "with --decide: the cap on seeds per point (default " +
                         std::to_string(kDefaultMaxSeeds) + ")")
      ->check(CLI::PositiveNumber);
  sweep_->add_option("--claims", claims_,
                     "with --decide: the claims to decide (default configs/claims.toml)");
  sweep_->add_flag("--quiet,-q", quiet_, "no progress display");
  sweep_->footer(
      "\nRe-running the same command skips finished runs and redoes unfinished ones.\n"
      "To spread a study over machines sharing a file system, run each command\n"
      "printed by --list (e.g. as a SLURM array: --index $SLURM_ARRAY_TASK_ID),\n"
      "then 'qpole aggregate DIR'.");
  aggregate_ = app.add_subcommand(
      "aggregate", "summarise a study directory's finished runs (summary.csv/json, curves/)");
  aggregate_->add_option("dir", aggregate_dir_, "study directory written by qpole sweep")
      ->required();
}

std::optional<int> SweepCommands::RunIfSelected() {
  if (*sweep_) return Sweep();
  if (*aggregate_) return Aggregate();
  return std::nullopt;
}

int SweepCommands::Sweep() {
  SweepRequest& r = request_;
  r.study = study_;
  r.out = out_;
  r.seeds = static_cast<size_t>(seeds_);
  if (index_ >= 0) r.index = static_cast<size_t>(index_);
  r.max_seeds = static_cast<size_t>(max_seeds_);
  r.claims = claims_;
  r.program = app_->get_name();
  r.progress = !quiet_;
  r.keep_going = StopOnSignal();
  const SweepOutcome o = qpole::Sweep(r, FrontEnd::kCli);
  if (r.list) {
    for (const std::string& line : o.listed) std::printf("%s\n", line.c_str());
    return 0;
  }
  if (o.sweep.stopped) {
    if (r.decide) {
      std::fprintf(stderr, "interrupted at look %zu (%zu seeds per point); rerun the same "
                   "command to continue\n", o.looks_run, o.seeds);
    } else {
      std::fprintf(stderr, "interrupted: %zu runs finished; rerun the same command to "
                   "continue\n", o.sweep.skipped + o.sweep.trained);
    }
    return 130;
  }
  if (r.decide) {
    std::printf("study %s: %zu point(s); %zu look(s), %zu seed(s) per point; %zu run(s) "
                "trained, %zu already finished (%s)\n",
                o.name.c_str(), o.points, o.looks_run, o.seeds, o.sweep.trained,
                o.sweep.skipped, FormatDuration(o.sweep.wall_seconds).c_str());
    for (const auto& v : o.report->verdicts) {
      std::printf("  %-24s %4zu seeds  %s: %s\n", VerdictName(v.verdict).c_str(), v.seeds,
                  v.claim_id.c_str(), v.text.c_str());
    }
    std::printf("  report:   %s\n  findings: %s\n", o.report->html.c_str(),
                o.report->findings.c_str());
  } else {
    std::printf("study %s: %zu point(s) x %zu seed(s); %zu run(s) trained, %zu already "
                "finished (%s)\n",
                o.name.c_str(), o.points, o.seeds, o.sweep.trained, o.sweep.skipped,
                FormatDuration(o.sweep.wall_seconds).c_str());
    std::printf("  study directory: %s\n", o.dir.c_str());
    if (o.sweep.aggregated) {
      std::printf("  summary:         %s\n", (o.dir / "summary.csv").c_str());
    }
  }
  ThrowIfRunsFailed(o.sweep.failed);
  return 0;
}

int SweepCommands::Aggregate() {
  AggregateResult r = AggregateStudy(aggregate_dir_);
  const fs::path dir = aggregate_dir_;
  std::printf("aggregated %zu of %zu runs over %zu point(s)\n", r.runs_finished,
              r.runs_planned, r.points);
  std::printf("  summary: %s\n  curves:  %s\n", (dir / "summary.csv").c_str(),
              (dir / "curves").c_str());
  return 0;
}

}  // namespace qpole
