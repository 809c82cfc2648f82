"""A small user script written against qpole's type stubs: mypy --strict
must accept it (tests/packaging/stubs_test.py). It is also run, so the
stubs' types are the ones the package returns."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

import qpole
import qpole.spaces
import qpole.vector


def episode_return(env: qpole.CartPole, seed: int) -> float:
    obs, info = env.reset(seed=seed)
    assert obs.dtype == np.float32 and isinstance(info, dict)
    total = 0.0
    while True:
        action = 1 if float(obs[2]) > 0.0 else 0
        obs, reward, terminated, truncated, info = env.step(action)
        total += reward
        if terminated or truncated:
            return total


def vector_steps(num_envs: int, steps: int) -> NDArray[np.float32]:
    venv = qpole.vector.CartPole(num_envs, threads=1, max_episode_steps=200, trig="numpy")
    assert venv.trig == "numpy"
    obs, _ = venv.reset(seed=[1] * num_envs)
    actions = np.zeros(num_envs, dtype=np.int64)
    for _ in range(steps):
        obs, rewards, terminated, truncated, _ = venv.step(actions)
        assert rewards.dtype == np.float32
        actions = (obs[:, 2] > 0).astype(np.int64)
    venv.step(obs[:, 2] > 0)  # bool actions
    venv.state = np.zeros((num_envs, 4))
    mask = np.zeros(num_envs, dtype=bool)
    mask[0] = True
    obs, _ = venv.reset(seed=7, options={"reset_mask": mask})
    seed: int = venv.np_random_seed
    assert seed == 7
    venv.close()
    return obs


def main() -> int:
    env = qpole.CartPole(gravity=9.8, max_episode_steps=None, kinematics_integrator="euler")
    trig: str = qpole.CartPole(trig="numpy").trig
    assert trig == "numpy"
    limit: int | None = env.max_episode_steps
    assert limit is None
    try:
        env.step(0)
    except qpole.ResetNeeded as e:
        before_reset: RuntimeError = e
    obs0, _ = env.reset(seed=1, options={"low": -0.01, "high": 0.01})
    assert abs(float(obs0[0])) <= 0.01
    ret = episode_return(env, seed=3)
    state: NDArray[np.float64] = env.state
    env.state = np.array([0.0, 0.0, 0.01, 0.0])
    generator: np.random.Generator = env.np_random
    low: NDArray[np.float32] = env.observation_space.low
    n: int = int(env.action_space.n)
    configs: Path = qpole.configs_dir()
    tuned = configs / "tuned" / "ddqn.toml"
    defaults: dict[str, object] = dict(qpole.ENV_DEFAULTS)
    box = qpole.spaces.Box(-1.0, 1.0, shape=(2,), seed=0)
    sample: NDArray[np.float32] = box.sample()
    try:
        qpole.CartPole(tau=-1.0)
    except qpole.Error as e:
        message: str = str(e)
    obs = vector_steps(4, 10)
    print(ret, state.shape, generator.integers(2), low.shape, n, tuned.is_file(), len(defaults),
          sample.shape, message, before_reset, obs.shape, qpole.__version__, qpole.HAVE_GYMNASIUM)
    return 0


if __name__ == "__main__":
    sys.exit(main())
