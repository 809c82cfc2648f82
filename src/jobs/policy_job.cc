#include "jobs/policy_job.h"

#include <algorithm>
#include <string>

#include "core/error.h"
#include "render/animation.h"

namespace qpole {
namespace fs = std::filesystem;

namespace {

// `seed` when given, else the run's eval seed; refused when negative.
uint64_t SeedOr(const std::optional<int64_t>& seed, int64_t run_seed, FrontEnd front_end) {
  const int64_t s = seed ? *seed : run_seed;
  if (s < 0) throw Error(OptionName(front_end, "seed") + " = " + std::to_string(s) + ", must be >= 0");
  return static_cast<uint64_t>(s);
}

void RequireEpisodes(int64_t episodes, FrontEnd front_end) {
  if (episodes < 1) {
    throw Error(OptionName(front_end, "episodes") + " = " + std::to_string(episodes) +
                ", must be >= 1");
  }
}

}  // namespace

RunPolicy::RunPolicy(const fs::path& run_dir, PolicyChoice choice)
    : bound_(std::make_unique<BoundRunConfig>()) {
  LoadRunConfig(run_dir, *bound_);
  const fs::path checkpoint = run_dir / "checkpoint.bin";
  std::error_code ec;
  if (!fs::exists(checkpoint, ec)) {
    throw Error(checkpoint.string() +
                " does not exist (sweeps delete checkpoints unless the study keeps them)");
  }
  policy_ = LoadPolicy(bound_->config(), checkpoint, choice);
}

EvalOutcome Evaluate(RunPolicy& p, const EvalRequest& request, FrontEnd front_end) {
  const RunConfig& c = p.config();
  const int64_t episodes = request.episodes.value_or(std::max<int64_t>(c.eval.episodes, 1));
  RequireEpisodes(episodes, front_end);
  EvalOutcome o;
  o.seed = static_cast<int64_t>(SeedOr(request.seed, c.eval.seed, front_end));
  o.max_episode_steps = c.eval.max_episode_steps;
  Policy& policy = p.policy();
  o.result = EvaluatePolicy([&](const Observation& obs) { return policy.Act(obs); }, EvalEnv(c),
                            episodes, static_cast<uint64_t>(o.seed));
  return o;
}

std::vector<RecordedEpisode> Record(RunPolicy& p, const RecordRequest& request,
                                    FrontEnd front_end) {
  const RunConfig& c = p.config();
  RequireEpisodes(request.episodes, front_end);
  if (c.eval.max_episode_steps <= 0) {
    throw Error("eval.max_episode_steps = " + std::to_string(c.eval.max_episode_steps) +
                ", must be > 0 to record an episode (it would never end)");
  }
  const uint64_t seed = SeedOr(request.seed, c.eval.seed, front_end);
  std::vector<RecordedEpisode> eps =
      RecordGreedyEpisodes(p.policy(), EvalEnv(c), static_cast<int>(request.episodes), seed);
  if (!request.out.empty()) {
    AnimationOptions o;
    o.fps = request.fps;
    WriteAnimation(eps, EvalEnv(c), request.out, o);
  }
  return eps;
}

}  // namespace qpole
