// CartPole, exactly as Gymnasium 1.4.0 defines it
// (gymnasium/envs/classic_control/cartpole.py, CartPoleEnv + TimeLimit).
//
// The physics keeps Gymnasium's operation order and constant expressions and
// is compiled with -ffp-contract=off, so states, observations, rewards and
// flags match Gymnasium bit for bit (tests/data/cartpole_golden_public.json).
// Based on Barto, Sutton & Anderson (1983).
#ifndef QPOLE_ENV_CARTPOLE_H_
#define QPOLE_ENV_CARTPOLE_H_

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "core/random.h"

namespace qpole {

enum class Integrator { kEuler, kSemiImplicitEuler };

// Physical and episode parameters. Defaults are CartPole-v1's.
struct CartPoleConfig {
  double gravity = 9.8;          // m/s^2, > 0
  double masscart = 1.0;         // kg, > 0
  double masspole = 0.1;         // kg, > 0
  double length = 0.5;           // m, half the pole's length, > 0
  double force_mag = 10.0;       // N, > 0
  double tau = 0.02;             // s between state updates, > 0
  Integrator integrator = Integrator::kEuler;
  // Termination thresholds. theta_threshold_radians defaults to Gymnasium's
  // 12 * 2 * pi / 360 (not the same double as radians(12)).
  double theta_threshold_radians = 12 * 2 * 3.141592653589793 / 360;
  double x_threshold = 2.4;      // m, > 0
  // Time limit: truncated once this many steps were taken; 0 = no limit.
  // CartPole-v1: 500, v0: 200.
  int64_t max_episode_steps = 500;
  // Reset draws each state variable uniform in [reset_low, reset_high).
  double reset_low = -0.05;
  double reset_high = 0.05;
  // Gymnasium's sutton_barto_reward: 0 per step, -1 on termination and after.
  bool sutton_barto_reward = false;
};

// Throws qpole::Error naming the field, its value and the allowed range when
// a parameter is invalid (masses, lengths, tau, force, thresholds positive,
// reset_low < reset_high, max_episode_steps >= 0, all finite).
void Validate(const CartPoleConfig& config);

using State = std::array<double, 4>;       // x, x_dot, theta, theta_dot
using Observation = std::array<float, 4>;  // float32 cast of State

// The sizes of an environment's spaces, for agents that must not hard-code
// them (EnvPool's spec): a Box observation of obs_dim floats and a Discrete
// action space of num_actions actions.
struct EnvSpec {
  int obs_dim = 0;
  int num_actions = 0;
};
// CartPole's: 4 observations (x, x_dot, theta, theta_dot), 2 actions (push
// left, push right).
inline EnvSpec CartPoleSpec() {
  return {static_cast<int>(std::tuple_size_v<Observation>), 2};
}

struct StepResult {
  Observation obs;
  double reward = 0.0;
  bool terminated = false;  // pole fell or cart left the track
  bool truncated = false;   // time limit reached (not termination)
};

class CartPole {
 public:
  explicit CartPole(const CartPoleConfig& config = {});

  // env.reset(seed=seed): reseeds the generator with
  // Pcg64(SeedSequence(seed)) and draws the state.
  Observation Reset(uint64_t seed);
  // env.reset(): continues the current generator, as Gymnasium's np_random
  // does. Before any seeded reset the generator is Pcg64(SeedSequence(0))
  // (Gymnasium would seed it from OS entropy; the Python env does, by
  // setting the generator first), so a fresh env's Reset() equals Reset(0).
  Observation Reset();
  // env.reset(options={"low": low, "high": high}): as Reset(), each state
  // variable uniform in [low, high) instead of the config's range.
  // REQUIRES: low, high and high - low finite, low <= high.
  Observation Reset(double low, double high);

  // env.step(action), action in {0, 1}. REQUIRES: Reset() was called.
  // After termination further steps return reward 0.0 (or -1 with
  // sutton_barto_reward) as Gymnasium does.
  StepResult Step(int action);
  // Step(action) with the cosine and sine of the pole angle state()[2]
  // given: the same result, bit for bit, when they are CosSin's. The vector
  // env computes them for a block of sub-environments first, so that the
  // library calls and the arithmetic of many envs overlap.
  StepResult Step(int action, double costheta, double sintheta);
  // cos(theta) and sin(theta) as Step computes them (the C library's).
  static void CosSin(double theta, double* costheta, double* sintheta);

  const State& state() const { return state_; }
  // Overwrites the state (as writing env.unwrapped.state does).
  void set_state(const State& state) { state_ = state; }
  int64_t elapsed_steps() const { return elapsed_steps_; }
  // Gymnasium's steps_beyond_terminated: nullopt until the episode
  // terminated, then the number of steps taken after that.
  std::optional<int64_t> steps_beyond_terminated() const {
    return steps_beyond_terminated_;
  }
  // Restores the episode counters; with set_state and set_rng_state, the
  // whole env (for pickling). REQUIRES: elapsed_steps >= 0.
  void set_episode_counters(int64_t elapsed_steps,
                            std::optional<int64_t> steps_beyond_terminated);
  const CartPoleConfig& config() const { return config_; }

  // Generator state, for checkpoints.
  Pcg64::State rng_state() const { return rng_.GetState(); }
  void set_rng_state(const Pcg64::State& s) { rng_.SetState(s); }

 private:
  CartPoleConfig config_;
  // Derived as Gymnasium derives them (total_mass = masspole + masscart, ...).
  double total_mass_;
  double polemass_length_;
  State state_{};
  Pcg64 rng_;
  int64_t elapsed_steps_ = 0;
  // Gymnasium's steps_beyond_terminated: nullopt while not terminated.
  std::optional<int64_t> steps_beyond_terminated_;
};

}  // namespace qpole

#endif  // QPOLE_ENV_CARTPOLE_H_
