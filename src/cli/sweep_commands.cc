#include "cli/sweep_commands.h"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "experiment/aggregate.h"
#include "experiment/progress.h"
#include "experiment/study.h"
#include "experiment/sweep.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

std::atomic<bool> sweep_interrupted{false};
void OnSweepSignal(int) { sweep_interrupted = true; }
bool SweepKeepGoing() { return !sweep_interrupted; }

}  // namespace

SweepCommands::SweepCommands(CLI::App& app) : app_(&app) {
  sweep_ = app.add_subcommand(
      "sweep", "run a study: every (grid point, seed) run, in parallel, resumable");
  sweep_->add_option("study", study_, "study file (TOML), e.g. configs/studies/tabular_alpha.toml")
      ->required();
  sweep_->add_option("--out", out_, "study directory (default runs/<study name>[-quick])");
  sweep_->add_option("--jobs,-j", jobs_, "runs in parallel (default: all cores)")
      ->check(CLI::PositiveNumber);
  sweep_->add_option("--seeds", seeds_, "seeds per point instead of the study's")
      ->check(CLI::PositiveNumber);
  sweep_->add_flag("--quick", quick_, "apply the study's [quick] overrides and quick_seeds");
  sweep_->add_flag("--list", list_,
                   "print one JSON line per run (id, point, seed, the command that runs "
                   "only it) and run nothing");
  sweep_->add_option("--index", index_, "run only run I (see --list); no aggregate")
      ->check(CLI::NonNegativeNumber);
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
  if (list_ && index_ >= 0) throw Error("give --list or --index, not both");
  StudyOptions so;
  so.quick = quick_;
  so.seeds = seeds_;
  Study study = Study::Load(study_, so);
  const fs::path out = out_.empty() ? DefaultStudyDir(study) : fs::path(out_);
  if (list_) {
    for (const std::string& line : ListRuns(study, out, app_->get_name())) {
      std::printf("%s\n", line.c_str());
    }
    return 0;
  }
  SweepOptions opt;
  opt.out_dir = out;
  opt.jobs = jobs_;
  if (index_ >= 0) opt.index = static_cast<size_t>(index_);
  opt.progress = !quiet_;
  std::signal(SIGINT, OnSweepSignal);
  std::signal(SIGTERM, OnSweepSignal);
  opt.keep_going = SweepKeepGoing;
  SweepResult r = RunSweep(study, opt);
  if (r.stopped) {
    std::fprintf(stderr,
                 "interrupted: %zu runs finished; rerun the same command to continue\n",
                 r.skipped + r.trained);
    return 130;
  }
  std::printf("study %s: %zu point(s) x %zu seed(s); %zu run(s) trained, %zu already "
              "finished (%s)\n",
              study.name().c_str(), study.points().size(), study.seeds(), r.trained,
              r.skipped, FormatDuration(r.wall_seconds).c_str());
  std::printf("  study directory: %s\n", out.c_str());
  if (r.aggregated) {
    std::printf("  summary:         %s\n", (out / "summary.csv").c_str());
  }
  if (!r.failed.empty()) {
    std::string list;
    for (const std::string& f : r.failed) list += "\n  " + f;
    throw NumericalError(std::to_string(r.failed.size()) +
                         " run(s) stopped on a numerical fault (their directories are left "
                         "unfinished):" + list);
  }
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
