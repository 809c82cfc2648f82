// Greedy episodes of a trained policy, recorded state by state, for
// animations (qpole render, report.html, the Python module).
#ifndef QPOLE_RENDER_RECORDING_H_
#define QPOLE_RENDER_RECORDING_H_

#include <cstdint>
#include <vector>

#include "env/cartpole.h"
#include "rl/policy.h"

namespace qpole {

// One episode: states[0] is the reset state, states[t + 1] the state after
// actions[t]; returns[t] the episode's return after that step. So
// states.size() == actions.size() + 1 == returns.size() + 1.
struct RecordedEpisode {
  std::vector<State> states;
  std::vector<int> actions;
  std::vector<double> returns;
  bool terminated = false;
};

// Runs `episodes` greedy episodes of `policy` on CartPole(env): the first
// reset with `seed`, later resets continuing its generator (as
// EvaluatePolicy does, so the returns equal `qpole eval`'s). REQUIRES:
// episodes >= 1 and env.max_episode_steps > 0 (each episode must end).
std::vector<RecordedEpisode> RecordGreedyEpisodes(Policy& policy,
                                                  const CartPoleConfig& env,
                                                  int episodes, uint64_t seed);

}  // namespace qpole

#endif  // QPOLE_RENDER_RECORDING_H_
