"""qpole.vector.CartPole: a batch of CartPoles stepped in C++, with Gymnasium
1.x VectorEnv semantics (SyncVectorEnv's default next-step autoreset)."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _args
from . import _compat
from . import _qpole
from .env import CartPole as _ScalarCartPole
from .env import _check_trig, _reset_bounds, _set_trig

__all__ = ["CartPole"]


class CartPole(_compat.VectorEnvBase):
    """``num_envs`` independent CartPoles.

    * ``reset(seed=s)`` seeds sub-environment i with ``s + i`` (a Python
      int: no wrapping at 2**64; a list seeds each; ``None`` continues each
      generator), so sub-environment i follows
      ``qpole.CartPole().reset(seed=s + i)`` bit for bit. A sub-environment
      never seeded is seeded from OS entropy at its first reset, as each of
      SyncVectorEnv's envs is. ``options={"low": l, "high": h}`` as the
      scalar env's (autoresets keep the default range, as SyncVectorEnv's).
    * Next-step autoreset: the ``step`` after sub-environment i terminated or
      was truncated resets it (its action is ignored) and returns the reset
      observation with reward 0 and both flags false.
    * Actions: an integer or bool array (or list) of num_envs values in
      {0, 1}; floats, strings and out-of-range values raise ``qpole.Error``,
      as the scalar env does.
    * ``options={"reset_mask": mask}`` resets only some sub-environments
      (Gymnasium 1.x's partial reset); ``state`` is assignable.
    * Observations (num_envs, 4) float32, rewards float32 (as Gymnasium's
      ``make_vec("CartPole-v1")``), terminated and truncated bool: fresh
      arrays each step, written by C++ directly.
    * ``max_episode_steps`` defaults to 500, as Gymnasium's CartPoleVectorEnv.
    * Pickling and ``copy.deepcopy`` keep every sub-environment's state,
      generator and counters and the pending autoresets.
    * Batches of 1024 or more are split over ``threads`` worker threads
      (default: one per core) with the GIL released; results do not depend on
      the thread count.
    * ``trig="numpy"``: each step's cosines and sines are ``np.cos`` and
      ``np.sin`` of the (num_envs,) float64 array of pole angles, one call
      each per step, as Gymnasium's CartPoleVectorEnv computes them (the
      scalar env's ``trig``; default ``"libm"``, the C library's).

    Keyword arguments are those of ``qpole.CartPole``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50, "autoreset_mode": None}

    def __init__(
        self, num_envs: int = 1, render_mode: str | None = None, threads: int = 0, *, trig: str = "libm",
        **params: Any,
    ):
        if render_mode is not None and render_mode != "rgb_array":
            raise _qpole.Error(f"render_mode = {render_mode!r}, must be None or 'rgb_array'")
        num_envs = _args.integer("num_envs", num_envs, minimum=1)
        threads = _args.integer("threads", threads, minimum=0)
        self._trig = _check_trig(trig)
        params.setdefault("max_episode_steps", 500)
        self._threads = threads
        self._make_core(num_envs, params)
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
        # Sub-environments not seeded yet: seeded from OS entropy at their
        # first reset without a seed.
        self._unseeded = np.ones(self.num_envs, dtype=bool)
        # np_random_seed: None until read or set by a seeded reset.
        self._np_random_seed: int | None = None

    def _make_core(self, num_envs: int, params: dict) -> None:
        self._core = _qpole.VectorCartPoleCore(num_envs, params, self._threads)
        _set_trig(self._core, self._trig)
        # The bound C++ method directly: no Python frame per step.
        self.step = self._core.step

    @property
    def trig(self) -> str:
        """Where the step's cos and sin come from: "libm" or "numpy" (the
        ``trig`` argument)."""
        return self._trig

    def reset(self, *, seed: int | list | None = None, options: dict | None = None):
        """Returns (obs (num_envs, 4), info {}).

        ``options``: ``"low"``/``"high"`` as the scalar env's (other keys are
        ignored), and ``"reset_mask"``, Gymnasium 1.x's partial reset (as
        SyncVectorEnv's): a bool array of num_envs values, at least one True;
        only those sub-environments are reset (seeded as ``seed`` gives them;
        a pending autoreset of theirs is cancelled), the others keep their
        state and pending autoreset and their rows are their current
        observations. The first reset must reset every sub-environment."""
        low, high = _reset_bounds(options, self.reset_low, self.reset_high)
        mask = None if options is None or "reset_mask" not in options else self._reset_mask(options["reset_mask"])
        given = seed
        if self._unseeded.any() and (seed is None or isinstance(seed, (list, tuple))):
            seeds = [None] * self.num_envs if seed is None else list(seed)
            if len(seeds) == self.num_envs:  # else the core refuses it
                seed = [int(np.random.SeedSequence().entropy) if s is None and fresh else s
                        for s, fresh in zip(seeds, self._unseeded)]
        if mask is None:
            obs = self._core.reset(seed, low, high)
        else:
            obs = self._core.reset_masked(seed, low, high, mask)
        self._unseeded[:] = False
        if isinstance(given, (list, tuple)):
            self._np_random_seed = -1  # several seeds: no one seed, as for an assigned generator
        elif given is not None:
            self._np_random_seed = int(given)  # as CartPoleVectorEnv's reset(seed=s)
        return obs, {}

    def _reset_mask(self, mask) -> np.ndarray:
        """options["reset_mask"] checked as SyncVectorEnv checks it."""
        n = self.num_envs
        allowed = f"must be a numpy bool array of shape ({n},) with at least one True"
        if not isinstance(mask, np.ndarray):
            raise _qpole.Error(f"options['reset_mask'] = {mask!r} ({type(mask).__name__}), {allowed}")
        if mask.shape != (n,) or mask.dtype != np.bool_:
            raise _qpole.Error(f"options['reset_mask'] has shape {mask.shape} and dtype {mask.dtype}, {allowed}")
        if not mask.any():
            raise _qpole.Error(f"options['reset_mask'] = {mask!r} has no True value, {allowed}")
        return mask

    def step(self, actions):  # replaced per instance by the C++ method
        """actions: num_envs integers in {0, 1}. Returns (obs, rewards float32,
        terminated, truncated, info)."""
        return self._core.step(actions)

    def render(self):
        """A tuple of num_envs frames (400, 600, 3) uint8 (of None before the
        first reset, as SyncVectorEnv's), or None without a render mode."""
        if self.render_mode is None:
            _compat.warn("You are calling render method without specifying any render mode.")
            return None
        if not self._core.was_reset:
            return (None,) * self.num_envs
        return self._core.render()

    @property
    def state(self) -> np.ndarray:
        """(num_envs, 4) float64 states (a copy), one row (x, x_dot, theta,
        theta_dot) per sub-environment. Assignable with a (num_envs, 4) array:
        the env then steps without a reset, as the scalar env (pending
        autoresets stay pending, as in CartPoleVectorEnv; sub-environments
        never seeded are first seeded from OS entropy)."""
        return self._core.state

    @state.setter
    def state(self, value) -> None:
        shape = f"({self.num_envs}, 4): (x, x_dot, theta, theta_dot) per sub-environment"
        try:
            state = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise _qpole.Error(f"state = {value!r}, must be numbers of shape {shape}") from None
        if state.shape != (self.num_envs, 4):
            raise _qpole.Error(f"state has shape {state.shape}, must be {shape}")
        if self._unseeded.any():
            self.reset()  # seeds the generators that autoresets draw from
        self._core.state = state

    @property
    def np_random_seed(self) -> int:
        """The seed of the last ``reset(seed=s)`` with an int ``s`` (``s``, as
        Gymnasium's CartPoleVectorEnv gives; sub-environment i was seeded with
        s + i), -1 after one with a list of seeds, and until a seeded reset an
        OS-entropy value, as gymnasium.vector.VectorEnv's."""
        if self._np_random_seed is None:
            self._np_random_seed = int(np.random.SeedSequence().entropy)
        return self._np_random_seed

    def close(self, **kwargs):
        """Marks the env closed (it holds no resources); there for the Gymnasium API."""
        self.closed = True

    def __repr__(self):
        return f"<qpole.vector.CartPole num_envs={self.num_envs}>"

    # -- pickling: every sub-environment's whole state and pending autoresets
    def __getstate__(self):
        d = dict(self.__dict__)
        core = d.pop("_core")
        d.pop("step", None)
        d["_core_state"] = (core.config, core.snapshot())
        return d

    def __setstate__(self, d):
        d = dict(d)
        config, snapshot = d.pop("_core_state")
        d.setdefault("_trig", "libm")  # pickled before trig existed
        self.__dict__.update(d)
        self._make_core(self.num_envs, config)
        self._core.restore(snapshot)
