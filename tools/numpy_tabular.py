#!/usr/bin/python3
"""The report's tabular Q-learning on CartPole in numpy: the speed baseline.

A faithful Python implementation of what qpole's `report` tabular preset
runs, written the way the report's own code would be (Gymnasium-style env,
np.random.Generator draws, float32 observations, np.digitize binning), so
that qpole's C++ can be timed against it. It is not used by the C++ build.

Algorithm (AMS 691.04 report, section IV; Watkins & Dayan 1992):
  * CartPole: Gymnasium 1.4.0 CartPoleEnv.step/reset, copied below with the
    same operation order; episodes are NOT limited to 500 steps (the report
    "let it run beyond 500"), only capped at --max-steps.
  * State: the float32 observation binned per dimension into [20, 50, 20, 50]
    equal-width bins over x +-4.800000190734863, x_dot +-10, theta
    +-0.41887903213500977 (the observation space's float32 bounds), theta_dot
    +-10; values outside fall in the edge bins.
  * Q-table initialised uniform in [0, 1).
  * epsilon-greedy: epsilon starts at 1 and drops by 0.0002 after every
    episode down to 0.25; a coin rng.random() < epsilon picks a random action
    (rng.integers(2)), else argmax Q(s, .) (first maximum on ties).
  * Penalty: when an episode terminates with return (steps so far, this one
    included) < 200, that last reward becomes -300.
  * Update: Q(s,a) += alpha * (r + gamma * max_a' Q(s',a') - Q(s,a)), with no
    bootstrap on termination (the target is r); truncation at the step cap
    bootstraps. alpha = 0.1, gamma = 0.95.

Prints the wall time, steps, steps/s and the average return of the last 100
episodes (returns are unpenalised: the number of steps).

  /usr/bin/python3 tools/numpy_tabular.py --episodes 10000
"""

import argparse
import math
import time

import numpy as np


class CartPoleEnv:
    """gymnasium/envs/classic_control/cartpole.py CartPoleEnv (1.4.0), without
    rendering or the passive checker; TimeLimit replaced by a step cap."""

    def __init__(self, max_episode_steps):
        self.gravity = 9.8
        self.masscart = 1.0
        self.masspole = 0.1
        self.total_mass = self.masspole + self.masscart
        self.length = 0.5
        self.polemass_length = self.masspole * self.length
        self.force_mag = 10.0
        self.tau = 0.02
        self.kinematics_integrator = "euler"
        self.theta_threshold_radians = 12 * 2 * math.pi / 360
        self.x_threshold = 2.4
        self.max_episode_steps = max_episode_steps
        self.np_random = None
        self.state = None
        self.steps_beyond_terminated = None
        self._elapsed_steps = 0

    def reset(self, seed=None):
        if seed is not None or self.np_random is None:
            self.np_random = np.random.Generator(
                np.random.PCG64(np.random.SeedSequence(seed)))
        self.state = self.np_random.uniform(low=-0.05, high=0.05, size=(4,))
        self.steps_beyond_terminated = None
        self._elapsed_steps = 0
        return np.array(self.state, dtype=np.float32), {}

    def step(self, action):
        x, x_dot, theta, theta_dot = self.state
        force = self.force_mag if action == 1 else -self.force_mag
        costheta = np.cos(theta)
        sintheta = np.sin(theta)
        temp = (force + self.polemass_length * np.square(theta_dot) * sintheta
                ) / self.total_mass
        thetaacc = (self.gravity * sintheta - costheta * temp) / (
            self.length * (4.0 / 3.0 - self.masspole * np.square(costheta)
                           / self.total_mass))
        xacc = temp - self.polemass_length * thetaacc * costheta / self.total_mass
        if self.kinematics_integrator == "euler":
            x = x + self.tau * x_dot
            x_dot = x_dot + self.tau * xacc
            theta = theta + self.tau * theta_dot
            theta_dot = theta_dot + self.tau * thetaacc
        else:
            x_dot = x_dot + self.tau * xacc
            x = x + self.tau * x_dot
            theta_dot = theta_dot + self.tau * thetaacc
            theta = theta + self.tau * theta_dot
        self.state = np.array((x, x_dot, theta, theta_dot), dtype=np.float64)
        terminated = bool(x < -self.x_threshold or x > self.x_threshold
                          or theta < -self.theta_threshold_radians
                          or theta > self.theta_threshold_radians)
        if not terminated:
            reward = 1.0
        elif self.steps_beyond_terminated is None:
            self.steps_beyond_terminated = 0
            reward = 1.0
        else:
            self.steps_beyond_terminated += 1
            reward = 0.0
        self._elapsed_steps += 1
        truncated = (self.max_episode_steps > 0
                     and self._elapsed_steps >= self.max_episode_steps)
        return (np.array(self.state, dtype=np.float32), reward, terminated,
                truncated, {})


BINS = [20, 50, 20, 50]
# The observation space's float32 bounds for x and theta (as qpole's
# TabularConfig), +-10 for the velocities.
LOW = [-4.800000190734863, -10.0, -0.41887903213500977, -10.0]
HIGH = [4.800000190734863, 10.0, 0.41887903213500977, 10.0]
ALPHA = 0.1
GAMMA = 0.95
EPSILON_START = 1.0
EPSILON_DECAY = 0.0002
EPSILON_MIN = 0.25
FAIL_THRESHOLD = 200
FAIL_PENALTY = -300.0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=10000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--max-steps", type=int, default=100000,
                        help="cap on one episode's length (0 = none)")
    args = parser.parse_args()

    # Interior edges of equal-width bins: np.digitize gives 0..n-1, and
    # values beyond either bound land in the edge bins.
    edges = [np.linspace(lo, hi, n + 1)[1:-1] for lo, hi, n in zip(LOW, HIGH, BINS)]

    def discretize(obs):
        return tuple(int(np.digitize(obs[i], edges[i])) for i in range(4))

    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(args.seed)))
    q = rng.uniform(0.0, 1.0, size=BINS + [2])
    env = CartPoleEnv(args.max_steps)
    epsilon = EPSILON_START
    returns = []
    total_steps = 0

    start = time.perf_counter()
    for episode in range(args.episodes):
        obs, _ = env.reset(seed=args.seed if episode == 0 else None)
        state = discretize(obs)
        episode_return = 0.0
        while True:
            if rng.random() < epsilon:
                action = int(rng.integers(2))
            else:
                action = int(np.argmax(q[state]))
            obs, reward, terminated, truncated, _ = env.step(action)
            episode_return += reward
            total_steps += 1
            next_state = discretize(obs)
            if terminated and episode_return < FAIL_THRESHOLD:
                reward = FAIL_PENALTY
            if terminated:
                target = reward
            else:
                target = reward + GAMMA * np.max(q[next_state])
            q[state + (action,)] += ALPHA * (target - q[state + (action,)])
            state = next_state
            if terminated or truncated:
                break
        returns.append(episode_return)
        epsilon = max(EPSILON_MIN, epsilon - EPSILON_DECAY)
    wall = time.perf_counter() - start

    last = returns[-100:]
    print(f"episodes {args.episodes}  steps {total_steps}  "
          f"wall {wall:.2f} s  steps/s {total_steps / wall:.0f}  "
          f"us/step {1e6 * wall / max(total_steps, 1):.2f}")
    print(f"final 100-episode average return {sum(last) / len(last):.2f}")


if __name__ == "__main__":
    main()
