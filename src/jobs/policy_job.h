// The policy jobs: `qpole eval`, `qpole render` and Python's Run.policy()
// (act, q_values, evaluate, record). A run directory's greedy policy,
// evaluated or recorded with the run's eval settings unless told otherwise.
#ifndef QPOLE_JOBS_POLICY_JOB_H_
#define QPOLE_JOBS_POLICY_JOB_H_

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "run/run.h"
#include "run/run_config.h"
#include "jobs/job.h"
#include "render/recording.h"
#include "rl/trainer.h"
#include "rl/policy.h"

namespace qpole {

// A run directory's policy and the config it was trained with.
class RunPolicy {
 public:
  // Loads `run_dir`'s config.toml and checkpoint.bin: the run's result
  // (kKept: the best-evaluated network where the run kept one) or its final
  // network. Throws Error naming the checkpoint when it is missing (sweeps
  // delete checkpoints unless the study keeps them), and as LoadRunConfig
  // and LoadPolicy do.
  RunPolicy(const std::filesystem::path& run_dir, PolicyChoice choice);

  const RunConfig& config() const { return bound_->config(); }
  Policy& policy() { return *policy_; }

 private:
  std::unique_ptr<BoundRunConfig> bound_;
  std::unique_ptr<Policy> policy_;
};

struct EvalRequest {
  std::optional<int64_t> episodes;  // default: the run's eval.episodes (at least 1)
  std::optional<int64_t> seed;      // the first reset's; default: the run's eval.seed
};

struct EvalOutcome {
  EvalResult result;
  int64_t seed = 0;               // the first reset's
  int64_t max_episode_steps = 0;  // the run's eval.max_episode_steps
};

// Greedy episodes of `policy` on the run's env with its eval time limit.
// Throws Error naming the option (in `front_end`'s words) for episodes < 1
// or a negative seed.
EvalOutcome Evaluate(RunPolicy& policy, const EvalRequest& request, FrontEnd front_end);

struct RecordRequest {
  int64_t episodes = 1;          // greedy episodes, one after another
  std::optional<int64_t> seed;   // the first reset's; default: the run's eval.seed
  std::filesystem::path out;     // an animation file (.gif, .mp4, .html, .svg); empty: none
  int fps = 50;                  // frames per second of the animation
};

// Records greedy episodes as Evaluate plays them and, when `out` is given,
// writes their animation (render/animation.h). Throws Error for episodes <
// 1, a negative seed, a run whose eval.max_episode_steps is 0 (an episode
// would never end), and as WriteAnimation does.
std::vector<RecordedEpisode> Record(RunPolicy& policy, const RecordRequest& request,
                                    FrontEnd front_end);

}  // namespace qpole

#endif  // QPOLE_JOBS_POLICY_JOB_H_
