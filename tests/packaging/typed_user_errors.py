"""Mistakes that qpole's stubs must let mypy catch: every line marked
`# error` must be reported, and no other (tests/packaging/stubs_test.py)."""

from __future__ import annotations

import numpy as np

import qpole
import qpole.vector

env = qpole.CartPole()
obs, info = env.reset(seed="3")  # error
obs, info = env.reset(3)  # error
obs, reward, terminated, truncated, info = env.step("left")  # error
name: str = reward  # error
env2 = qpole.CartPole(gravty=9.8)  # error
env3 = qpole.CartPole(kinematics_integrator="rk4")  # error
env4 = qpole.CartPole(trig="math")  # error
venv = qpole.vector.CartPole(4, render_mode="human")  # error
rows: int = venv.reset(seed=0)[0]  # error
venv.reset(seed=np.array([0, 1, 2, 3]))  # error
run = qpole.train("configs/seed/tabular.toml", seed=1.5)  # error
steps: str = run.summary  # error
qpole.train("configs/seed/tabular.toml", set=["tabular.episodes", 5])  # error
policy = qpole.load("runs/x").policy(final="yes")  # error
study = qpole.sweep("s.toml", jobs="2")  # error
qpole.reproduce(only="tabular_alpha")  # error
missing = qpole.no_such_function()  # error
path: int = qpole.configs_dir()  # error
limit: int = env.max_episode_steps  # error
ok = np.zeros(3)
qpole.train("configs/seed/tabular.toml", set="tabular.episodes=5")
qpole.train(resume="runs/x", set={"tabular.episodes": np.int64(10)})
