#include "cli/tune_commands.h"

#include <cstdio>
#include <filesystem>

#include "cli/interrupt.h"
#include "run/progress.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

std::string Interval(const HeldoutResult& h) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "mean %.4g, 95%% interval [%.4g, %.4g]", h.mean, h.ci_low,
                h.ci_high);
  return buf;
}

}  // namespace

TuneCommands::TuneCommands(CLI::App& app) {
  tune_ = app.add_subcommand(
      "tune", "tune a config: random search with successive halving, then a held-out check");
  tune_->add_option("space", space_, "space file (TOML), e.g. configs/tune/dqn.toml")->required();
  tune_->add_option("--out", out_, "tuning directory")->required();
  tune_->add_option("--jobs,-j", request_.jobs, "runs in parallel (default: all cores)")
      ->check(CLI::PositiveNumber);
  tune_->add_option("--trials", request_.trials,
                    "configs to draw instead of the space's tune.trials; on an existing "
                    "tuning, more than it has adds trials to it")
      ->check(CLI::PositiveNumber);
  tune_->add_flag("--list", request_.list,
                  "train nothing: print one JSON line per run of the next study with "
                  "unfinished runs (as sweep --list), each with the command that runs it");
  tune_->add_flag("--quiet,-q", quiet_, "no progress display");
  tune_->footer(
      "\nWrites DIR/best.toml (the preset, its header recording the space, budget, seeds,\n"
      "objective and held-out result), DIR/tune.json and DIR/report.html. Every trial run\n"
      "is a run directory of a study DIR/rung-K. Re-running the same command keeps\n"
      "finished runs and redoes unfinished ones; the result does not depend on --jobs.\n"
      "On a cluster with a shared directory: run the commands --list prints (e.g. as a\n"
      "SLURM array), then --list again for the next rung, until it prints nothing.");
}

std::optional<int> TuneCommands::RunIfSelected() {
  if (*tune_) return Tune();
  return std::nullopt;
}

int TuneCommands::Tune() {
  request_.space = space_;
  request_.out = out_;
  request_.progress = !quiet_;
  request_.keep_going = StopOnSignal();
  request_.program = tune_->get_parent()->get_name();
  const TuneOutcome o = qpole::Tune(request_, FrontEnd::kCli);
  const TuneSpace& space = o.space;
  const TuneResult& r = o.result;
  if (request_.list && r.stopped && !r.listed.empty()) {
    for (const std::string& line : r.listed) std::printf("%s\n", line.c_str());
    return 0;
  }
  if (request_.list && !r.stopped) {
    std::fprintf(stderr, "every run has finished; %s written\n",
                 (fs::path(out_) / "best.toml").c_str());
    return 0;
  }
  if (r.stopped) {
    std::fprintf(stderr, "interrupted: rerun the same command to continue\n");
    return 130;
  }
  const fs::path out = out_;
  // The count is of drawn trials; the base trial, where there is one, is
  // named apart, so that "best base" cannot read as a count of it.
  std::printf("tune %s: %zu trials%s, best %s; %zu run(s) trained, %zu already finished (%s)\n",
              space.name().c_str(), space.trials(),
              space.base_trial() ? " and the base config" : "", r.best_id.c_str(),
              r.runs_trained, r.runs_skipped, FormatDuration(r.wall_seconds).c_str());
  if (space.heldout_seeds().empty()) {
    std::printf("  no held-out seeds (tune.heldout_seeds = [])\n");
  } else {
    std::printf("  held-out %s: best %s\n", space.metric().c_str(), Interval(r.best).c_str());
    if (r.base_won) {
      std::printf("  held-out %s: base the same config (the base trial won)\n",
                  space.metric().c_str());
    } else {
      std::printf("  held-out %s: base %s\n", space.metric().c_str(), Interval(r.base).c_str());
    }
    std::printf("  %s\n", DescribeHeldoutSolved(space, r).c_str());
    if (!r.warning.empty()) std::printf("  %s\n", r.warning.c_str());
  }
  std::printf("  %s\n", r.preset.c_str());
  std::printf("  preset: %s\n  trials: %s\n  report: %s\n", (out / "best.toml").c_str(),
              (out / "tune.json").c_str(), (out / "report.html").c_str());
  if (!r.failed.empty()) {
    std::fprintf(stderr, "%zu run(s) stopped on a numerical fault and scored as failed:\n",
                 r.failed.size());
    for (const std::string& f : r.failed) std::fprintf(stderr, "  %s\n", f.c_str());
  }
  return 0;
}

}  // namespace qpole
