#include <algorithm>
#include <cmath>

#include "rl/trainer.h"
#include "core/error.h"

namespace qpole {

EvalResult EvaluatePolicy(const std::function<int(const Observation&)>& policy,
                          const CartPoleConfig& config, int64_t episodes,
                          uint64_t seed) {
  QPOLE_CHECK_GE(episodes, int64_t{1});
  QPOLE_CHECK(config.max_episode_steps > 0);
  CartPole env(config);
  EvalResult r;
  r.episodes = episodes;
  for (int64_t e = 0; e < episodes; ++e) {
    Observation obs = e == 0 ? env.Reset(seed) : env.Reset();
    double ret = 0;
    while (true) {
      StepResult s = env.Step(policy(obs));
      ret += s.reward;
      obs = s.obs;
      if (s.terminated || s.truncated) break;
    }
    r.returns.push_back(ret);
  }
  double sum = 0;
  for (double v : r.returns) sum += v;
  r.mean = sum / episodes;
  double ss = 0;
  for (double v : r.returns) ss += (v - r.mean) * (v - r.mean);
  r.std = std::sqrt(ss / episodes);
  r.min = *std::min_element(r.returns.begin(), r.returns.end());
  r.max = *std::max_element(r.returns.begin(), r.returns.end());
  return r;
}

}  // namespace qpole
