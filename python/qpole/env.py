"""qpole.CartPole: Gymnasium 1.4.0's CartPoleEnv computed in C++, bit for bit
equal to gymnasium.envs.classic_control.CartPoleEnv."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _args
from . import _compat
from . import _qpole

# Keyword arguments and defaults: CartPoleEnv's (no time limit in the class;
# gymnasium.make adds CartPole-v1's TimeLimit of 500).
ENV_DEFAULTS: dict[str, Any] = dict(_qpole.validate_env_config({}), max_episode_steps=None)

_qpole.set_reset_needed(_compat.ResetNeeded)

# Where a step's cos(theta) and sin(theta) come from (the ``trig`` argument).
_TRIG_CHOICES = ("libm", "numpy")


def _check_trig(trig: Any) -> str:
    """The ``trig`` argument, checked: "libm" or "numpy"."""
    if not isinstance(trig, str) or trig not in _TRIG_CHOICES:
        raise _qpole.Error(
            f"trig = {trig!r}, must be 'libm' (the C library's cos and sin, the default) or 'numpy' "
            "(np.cos and np.sin of float64, as Gymnasium's CartPole computes them)"
        )
    return trig


def _set_trig(core: Any, trig: str) -> None:
    """Gives the core numpy's cos and sin for trig="numpy" (looked up now, so
    a numpy.cos patched before the env is made is the one it calls)."""
    if trig == "numpy":
        core.set_trig(np.cos, np.sin)


def _reset_bounds(options: dict | None, low: float, high: float) -> tuple[float, float]:
    """Gymnasium's reset options (utils.maybe_parse_reset_bounds): "low" and
    "high" replace the default range; other keys are ignored, as Gymnasium's
    CartPole ignores them (wrappers and vector envs pass their own)."""
    if options is None:
        return low, high
    if not isinstance(options, dict):
        raise _qpole.Error(f"options = {options!r}, must be None or a dict (CartPole reads 'low' and 'high')")
    if "low" in options:
        low = _args.number("options['low']", options["low"])
    if "high" in options:
        high = _args.number("options['high']", options["high"])
    if not (np.isfinite(low) and np.isfinite(high) and np.isfinite(high - low)):
        raise _qpole.Error(f"options: low = {low!r}, high = {high!r}, must be finite (and high - low finite)")
    if low > high:
        raise _qpole.Error(f"options: low = {low!r} > high = {high!r}, must satisfy low <= high")
    return low, high


class CartPole(_compat.EnvBase):
    """CartPole with the Gymnasium 1.x API: Gymnasium's CartPoleEnv computed in
    C++, bit for bit.

    Every parameter of qpole's env config is a keyword argument: ``gravity``,
    ``masscart``, ``masspole``, ``length`` (half the pole), ``force_mag``,
    ``tau``, ``kinematics_integrator`` ("euler" or "semi-implicit euler"),
    ``theta_threshold_radians``, ``x_threshold``, ``max_episode_steps``,
    ``reset_low``/``reset_high`` and ``sutton_barto_reward``.
    A bad value raises ``qpole.Error`` (a ``ValueError``) naming it.
    ``max_episode_steps`` is an integer >= 1 or None (no limit); 0 is refused,
    as Gymnasium's ``TimeLimit(env, 0)`` refuses it.

    ``trig``: where each step's ``cos(theta)`` and ``sin(theta)`` come from.
    ``"libm"`` (the default): the C library's, computed in C++. ``"numpy"``:
    ``np.cos`` and ``np.sin`` of the float64 angle, as Gymnasium's CartPole
    computes them, so that the env equals Gymnasium's bit for bit with this
    numpy also where numpy's differ from the C library's (numpy 1.24's SVML
    loops on AVX-512 CPUs); each step then makes two numpy calls.

    Time limit: like CartPoleEnv, the class has none by default
    (``max_episode_steps=None``), so ``TimeLimit(qpole.CartPole(), N)``
    truncates at N as for CartPoleEnv, and ``gymnasium.make("qpole/CartPole-v1")``
    adds CartPole-v1's TimeLimit of 500. ``max_episode_steps=N`` truncates
    inside the class instead (without gymnasium, the way to get CartPole-v1).

    Randomness: as gymnasium.Env, the generator is seeded from OS entropy
    (``np.random.SeedSequence()``) at the first reset without a seed;
    ``np_random`` is a live ``np.random.Generator``: drawing from it advances
    the env's generator. Pickling and ``copy.deepcopy`` keep the whole state
    (physics, generator, counters): the copy continues bit for bit.

    ``render_mode="rgb_array"``: ``render()`` returns a 400 x 600 x 3 uint8
    frame in Gymnasium's geometry, drawn in C++ (None before any reset).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, render_mode: str | None = None, *, trig: str = "libm", **params: Any):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise _qpole.Error(
                f"render_mode = {render_mode!r}, must be None or 'rgb_array' ('human' is not supported)"
            )
        self.render_mode = render_mode
        self._trig = _check_trig(trig)
        params.setdefault("max_episode_steps", None)
        self._make_core(params)
        config = self._core.config
        for k, v in config.items():
            setattr(self, k, v)
        self.total_mass = self.masspole + self.masscart
        self.polemass_length = self.masspole * self.length
        high = np.array(
            [self.x_threshold * 2, np.inf, self.theta_threshold_radians * 2, np.inf],
            dtype=np.float32,
        )
        self.observation_space = _compat.spaces.Box(-high, high, dtype=np.float32)
        self.action_space = _compat.spaces.Discrete(2)
        # The generator: the C++ one until np_random hands out a numpy
        # Generator, which is then the env's generator until a seeded reset.
        self._generator: np.random.Generator | None = None
        self._np_random_seed: int | None = None  # None: not seeded yet

    def _make_core(self, params: dict) -> None:
        self._core = _qpole.CartPoleCore(params)
        self._core.warn = _compat.warn
        _set_trig(self._core, self._trig)
        # The bound C++ method directly: no Python frame per step.
        self.step = self._core.step

    # -- Gymnasium API ------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Returns (obs, info). ``seed`` (an integer >= 0, any size) reseeds
        the generator as Gymnasium's ``reset(seed)`` does (numpy's
        SeedSequence + PCG64, exactly); without it the generator continues
        (seeded from OS entropy the first time). ``options``: ``{"low": l,
        "high": h}`` draws the state uniform in [l, h) (default: reset_low,
        reset_high); other keys are ignored, as by Gymnasium's CartPole."""
        low, high = _reset_bounds(options, self.reset_low, self.reset_high)
        if seed is not None:
            seed = _args.integer("seed", seed, minimum=0, allow_none=True)
            self._generator = None
            obs = self._core.reset(seed, low, high)
            self._np_random_seed = seed
        elif self._generator is not None:
            obs = self._core.start_episode(self._generator.uniform(low=low, high=high, size=(4,)))
        elif self._np_random_seed is None:
            entropy = int(np.random.SeedSequence().entropy)
            obs = self._core.reset(entropy, low, high)
            self._np_random_seed = entropy
        else:
            obs = self._core.reset(None, low, high)
        return obs, {}

    def step(self, action):  # replaced per instance by the C++ method
        """Returns (obs, reward, terminated, truncated, info)."""
        return self._core.step(action)

    def render(self):
        """The current state drawn as a (400, 600, 3) uint8 frame with
        ``render_mode="rgb_array"``; None without a render mode (with a
        warning) or before the first reset, as Gymnasium's CartPole."""
        if self.render_mode is None:
            _compat.warn(
                "You are calling render method without specifying any render mode. "
                'You can specify the render_mode at initialization, e.g. qpole.CartPole(render_mode="rgb_array")'
            )
            return None
        if not self._core.has_state:
            return None
        return self._core.render()

    def close(self):
        """Does nothing (the env holds no resources); there for the Gymnasium API."""
        pass

    # -- state and generator -------------------------------------------------
    @property
    def state(self) -> np.ndarray:
        """(x, x_dot, theta, theta_dot) as float64 (a copy). Assignable; the env
        can then step without a reset, as Gymnasium's."""
        return self._core.state

    @state.setter
    def state(self, value) -> None:
        try:
            state = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise _qpole.Error(f"state = {value!r}, must be 4 numbers (x, x_dot, theta, theta_dot)") from None
        if state.shape != (4,):
            raise _qpole.Error(f"state = {value!r} has shape {state.shape}, must be 4 numbers (x, x_dot, theta, theta_dot)")
        self._core.state = state

    @property
    def np_random(self) -> np.random.Generator:
        """The env's generator, live: a numpy Generator (PCG64) that reset()
        draws from, so drawing from it advances the env. The same object until
        a seeded reset replaces it, as in gymnasium.Env. Assign a Generator to
        replace it (np_random_seed then reads -1)."""
        if self._generator is None:
            if self._np_random_seed is None:
                seq = np.random.SeedSequence()
                self._np_random_seed = int(seq.entropy)
                self._generator = np.random.Generator(np.random.PCG64(seq))
            else:
                state, inc, has_uint32, uinteger = self._core.rng_state()
                bg = np.random.PCG64()
                bg.state = {
                    "bit_generator": "PCG64",
                    "state": {"state": state, "inc": inc},
                    "has_uint32": int(has_uint32),
                    "uinteger": uinteger,
                }
                self._generator = np.random.Generator(bg)
        return self._generator

    @np_random.setter
    def np_random(self, value: np.random.Generator) -> None:
        if not isinstance(value, np.random.Generator):
            raise _qpole.Error(f"np_random = {value!r}, must be a numpy.random.Generator")
        self._generator = value
        self._np_random_seed = -1

    # gymnasium.Env keeps its generator in _np_random (its env checker reads
    # it): here it is np_random.
    @property
    def _np_random(self) -> np.random.Generator:
        return self.np_random

    @_np_random.setter
    def _np_random(self, value) -> None:
        if value is not None:
            self.np_random = value

    @property
    def np_random_seed(self) -> int:
        """The seed of the last seeded reset (the OS entropy when the env
        seeded itself; -1 after np_random was assigned), as Gymnasium's."""
        if self._np_random_seed is None:
            self.np_random  # seeds from OS entropy, as gymnasium.Env does
        return self._np_random_seed

    @property
    def trig(self) -> str:
        """Where the step's cos and sin come from: "libm" or "numpy" (the
        ``trig`` argument)."""
        return self._trig

    @property
    def elapsed_steps(self) -> int:
        """Steps since the last reset (what ``max_episode_steps`` truncates on)."""
        return self._core.elapsed_steps

    def __repr__(self):
        return f"<qpole.CartPole{'' if self.spec is None else ' ' + str(self.spec.id)}>"

    # -- pickling: the whole state, so that a copy continues bit for bit ------
    def __getstate__(self):
        d = dict(self.__dict__)
        core = d.pop("_core")
        d.pop("step", None)
        d["_core_state"] = (core.config, core.state, core.rng_state(), core.episode())
        return d

    def __setstate__(self, d):
        d = dict(d)
        config, state, rng, episode = d.pop("_core_state")
        d.setdefault("_trig", "libm")  # pickled before trig existed
        self.__dict__.update(d)
        self._make_core(config)
        self._core.state = state
        self._core.set_rng_state(*rng)
        self._core.set_episode(*episode)


def _gymnasium_entry(**kwargs):
    """gymnasium.make's entry point: the time limit is gymnasium's TimeLimit
    (the registered max_episode_steps), as for Gymnasium's own CartPole."""
    return CartPole(**kwargs)


_gymnasium_entry.metadata = CartPole.metadata  # type: ignore[attr-defined]
