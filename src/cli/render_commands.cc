#include "cli/render_commands.h"

#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "experiment/run.h"
#include "render/animation.h"
#include "render/recording.h"

namespace qpole {
namespace fs = std::filesystem;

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
  BoundRunConfig bound;
  LoadRunConfig(run_dir_, bound);
  const RunConfig& c = bound.config();
  const fs::path checkpoint = fs::path(run_dir_) / "checkpoint.bin";
  if (!fs::exists(checkpoint)) {
    throw Error("qpole render: " + checkpoint.string() +
                " does not exist (sweeps delete checkpoints unless the study keeps them)");
  }
  std::unique_ptr<Policy> policy =
      LoadPolicy(c, checkpoint, final_ ? PolicyChoice::kFinal : PolicyChoice::kKept);
  CartPoleConfig env = c.env;
  env.max_episode_steps = c.eval.max_episode_steps;
  if (env.max_episode_steps <= 0) {
    throw Error("qpole render: eval.max_episode_steps = " +
                std::to_string(env.max_episode_steps) + ", must be > 0 to end an episode");
  }
  const uint64_t seed = static_cast<uint64_t>(seed_ >= 0 ? seed_ : c.eval.seed);
  std::vector<RecordedEpisode> eps = RecordGreedyEpisodes(*policy, env, episodes_, seed);
  AnimationOptions o;
  o.fps = fps_;
  WriteAnimation(eps, env, out_, o);
  std::printf("%s: %d episode(s) of the %s policy, returns:", out_.c_str(), episodes_,
              policy->which().c_str());
  for (const RecordedEpisode& ep : eps) std::printf(" %.0f", ep.returns.back());
  std::printf("\n");
  return 0;
}

}  // namespace qpole
