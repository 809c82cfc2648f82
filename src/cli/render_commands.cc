#include "cli/render_commands.h"

#include <cstdio>

#include "jobs/policy_job.h"

namespace qpole {

RenderCommands::RenderCommands(CLI::App& app) {
  render_ = app.add_subcommand(
      "render", "animate greedy episodes of a run's policy (GIF, MP4, HTML or SVG)");
  render_->add_option("run_dir", run_dir_, "a run directory written by qpole train")->required();
  render_->add_option("--out", out_, "animation file: .gif, .mp4 (need ffmpeg), .html or .svg")
      ->required();
  render_->add_flag("--final", final_,
                    "the final network instead of the run's result (the best-evaluated one "
                    "when the run kept it)");
  render_->add_option("--episodes", episodes_, "greedy episodes, one after another (default 1)")
      ->check(CLI::Range(1, 100));
  render_->add_option("--seed", seed_, "seed of the first reset (default: the run's eval.seed)")
      ->check(CLI::NonNegativeNumber);
  render_->add_option("--fps", fps_, "frames per second (default 50: real time)")
      ->check(CLI::Range(1, 1000));
}

std::optional<int> RenderCommands::RunIfSelected() {
  if (*render_) return Render();
  return std::nullopt;
}

int RenderCommands::Render() {
  RunPolicy p(run_dir_, final_ ? PolicyChoice::kFinal : PolicyChoice::kKept);
  RecordRequest request;
  request.episodes = episodes_;
  if (seed_ >= 0) request.seed = seed_;
  request.out = out_;
  request.fps = fps_;
  const std::vector<RecordedEpisode> eps = Record(p, request, FrontEnd::kCli);
  std::printf("%s: %d episode(s) of the %s policy, returns:", out_.c_str(), episodes_,
              p.policy().which().c_str());
  for (const RecordedEpisode& ep : eps) std::printf(" %.0f", ep.returns.back());
  std::printf("\n");
  return 0;
}

}  // namespace qpole
