#include "render/recording.h"

#include "core/error.h"

namespace qpole {

std::vector<RecordedEpisode> RecordGreedyEpisodes(Policy& policy,
                                                  const CartPoleConfig& env_config,
                                                  int episodes, uint64_t seed) {
  QPOLE_CHECK(episodes >= 1 && env_config.max_episode_steps > 0);
  CartPole env(env_config);
  std::vector<RecordedEpisode> out(static_cast<size_t>(episodes));
  for (int e = 0; e < episodes; ++e) {
    RecordedEpisode& ep = out[e];
    Observation obs = e == 0 ? env.Reset(seed) : env.Reset();
    ep.states.push_back(env.state());
    double ret = 0.0;
    for (;;) {
      const int a = policy.Act(obs);
      const StepResult r = env.Step(a);
      ret += r.reward;
      ep.actions.push_back(a);
      ep.returns.push_back(ret);
      ep.states.push_back(env.state());
      obs = r.obs;
      if (r.terminated || r.truncated) {
        ep.terminated = r.terminated;
        break;
      }
    }
  }
  return out;
}

}  // namespace qpole
