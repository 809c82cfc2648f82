// The `qpole render` subcommand: greedy episodes of a run's policy as an
// animation (render/animation.h).
//
//   qpole render RUN_DIR --out FILE [--final] [--episodes N] [--seed S]
//                [--fps F]
//
// FILE's extension picks the format: .gif or .mp4 (encoded by ffmpeg), .html
// or .svg (self-contained). Episodes run on CartPole-v1 with the run's env
// parameters and eval.max_episode_steps; the first reset uses --seed
// (default: the run's eval.seed), so the returns are those of `qpole eval`.
#ifndef QPOLE_CLI_RENDER_COMMANDS_H_
#define QPOLE_CLI_RENDER_COMMANDS_H_

#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace qpole {

class RenderCommands {
 public:
  // Registers the subcommand on `app` (before app.parse()).
  explicit RenderCommands(CLI::App& app);
  // After app.parse(): runs it if chosen and returns its exit status;
  // otherwise nullopt. qpole::Error propagates (exit status 2).
  std::optional<int> RunIfSelected();

 private:
  int Render();

  CLI::App* render_;
  std::string run_dir_;
  std::string out_;
  bool final_ = false;
  int episodes_ = 1;
  int64_t seed_ = -1;
  int fps_ = 50;
};

}  // namespace qpole

#endif  // QPOLE_CLI_RENDER_COMMANDS_H_
