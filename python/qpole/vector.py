"""qpole.vector.CartPole: a batch of CartPoles stepped in C++, with Gymnasium
1.x VectorEnv semantics (SyncVectorEnv's default next-step autoreset)."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _compat
from . import _qpole
from .env import CartPole as _ScalarCartPole

__all__ = ["CartPole"]


class CartPole(_compat.VectorEnvBase):
    """``num_envs`` independent CartPoles.

    * ``reset(seed=s)`` seeds sub-environment i with ``s + i`` (a list seeds
      each; ``None`` continues each generator), so sub-environment i follows
      ``qpole.CartPole().reset(seed=s + i)`` bit for bit.
    * Next-step autoreset: the ``step`` after sub-environment i terminated or
      was truncated resets it (its action is ignored) and returns the reset
      observation with reward 0 and both flags false.
    * Observations (num_envs, 4) float32, rewards float64, terminated and
      truncated bool: fresh arrays each step, written by C++ directly.
    * Batches of 1024 or more are split over ``threads`` worker threads
      (default: one per core) with the GIL released; results do not depend on
      the thread count.

    Keyword arguments are those of ``qpole.CartPole``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50, "autoreset_mode": None}

    def __init__(self, num_envs: int = 1, render_mode: str | None = None, threads: int = 0, **params: Any):
        if render_mode is not None and render_mode != "rgb_array":
            raise _qpole.Error(f"render_mode = {render_mode!r}, must be None or 'rgb_array'")
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)):
            raise _qpole.Error(f"num_envs = {num_envs!r}, must be an integer >= 1")
        self._core = _qpole.VectorCartPoleCore(int(num_envs), params, int(threads))
        self.step = self._core.step
        self.num_envs = int(num_envs)
        self.render_mode = render_mode
        single = _ScalarCartPole(**params)
        self.single_observation_space = single.observation_space
        self.single_action_space = single.action_space
        self.observation_space = _compat.batch_space(self.single_observation_space, self.num_envs)
        self.action_space = _compat.batch_space(self.single_action_space, self.num_envs)
        if _compat.HAVE_GYMNASIUM:
            from gymnasium.vector import AutoresetMode

            self.metadata = dict(self.metadata, autoreset_mode=AutoresetMode.NEXT_STEP)
        else:
            self.metadata = dict(self.metadata, autoreset_mode="next_step")
        for k, v in self._core.config.items():
            setattr(self, k, v)
        self.closed = False

    def reset(self, *, seed: int | list | None = None, options: dict | None = None):
        """Returns (obs (num_envs, 4), info {})."""
        if options:
            raise _qpole.Error(f"options = {options!r}: qpole.vector.CartPole takes no reset options")
        return self._core.reset(seed), {}

    def step(self, actions):  # replaced per instance by the C++ method
        """actions: num_envs integers in {0, 1}. Returns (obs, rewards,
        terminated, truncated, info)."""
        return self._core.step(actions)

    def render(self):
        """A tuple of num_envs frames (400, 600, 3) uint8, or None without a render mode."""
        if self.render_mode is None:
            _compat.warn("You are calling render method without specifying any render mode.")
            return None
        return self._core.render()

    @property
    def state(self) -> np.ndarray:
        """(num_envs, 4) float64 states (a copy)."""
        return self._core.state

    def close(self, **kwargs):
        """Marks the env closed (it holds no resources); there for the Gymnasium API."""
        self.closed = True

    def __repr__(self):
        return f"<qpole.vector.CartPole num_envs={self.num_envs}>"
