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
#include "report/decide.h"
#include "report/study_report.h"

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
  sweep_->add_flag("--decide", decide_,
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
  if (!decide_ && (max_seeds_ > 0 || !claims_.empty())) {
    throw Error(std::string(max_seeds_ > 0 ? "--max-seeds" : "--claims") +
                " is given without --decide");
  }
  if (decide_ && (list_ || index_ >= 0)) {
    throw Error("--decide chooses its runs look by look; it cannot be combined with --list or "
                "--index (run a fixed number of seeds with --seeds for those)");
  }
  if (decide_) return Decide(study, opt);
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

int SweepCommands::Decide(const Study& study, const SweepOptions& opt) {
  ReportOptions ro = ProjectReportOptions("", claims_);
  StudyOptions so;
  so.quick = quick_;
  const LooksResult r = DecideSweep(study, so, opt, seeds_ > 0 ? static_cast<size_t>(seeds_) : 10,
                                    max_seeds_ > 0 ? static_cast<size_t>(max_seeds_) : kDefaultMaxSeeds,
                                    ro.claims);
  if (r.sweep.stopped) {
    std::fprintf(stderr, "interrupted at look %zu (%zu seeds per point); rerun the same command "
                 "to continue\n", r.looks_run, r.seeds);
    return 130;
  }
  std::printf("study %s: %zu point(s); %zu look(s), %zu seed(s) per point; %zu run(s) trained, "
              "%zu already finished (%s)\n",
              study.name().c_str(), study.points().size(), r.looks_run, r.seeds, r.sweep.trained,
              r.sweep.skipped, FormatDuration(r.sweep.wall_seconds).c_str());
  ro.progress = !quiet_;
  const ReportResult report = WriteReport(opt.out_dir, ro);
  for (const auto& v : report.verdicts) {
    std::printf("  %-24s %4zu seeds  %s: %s\n", VerdictName(v.verdict).c_str(), v.seeds,
                v.claim_id.c_str(), v.text.c_str());
  }
  std::printf("  report:   %s\n  findings: %s\n", report.html.c_str(),
              report.findings.c_str());
  if (!r.sweep.failed.empty()) {
    std::string list;
    for (const std::string& f : r.sweep.failed) list += "\n  " + f;
    throw NumericalError(std::to_string(r.sweep.failed.size()) +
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
