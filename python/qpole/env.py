"""qpole.CartPole: Gymnasium 1.4.0's CartPole-v1 (with its TimeLimit), computed
in C++, bit for bit equal to gymnasium.envs.classic_control.CartPoleEnv."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _compat
from . import _qpole

# Keyword arguments and defaults (CartPole-v1's).
ENV_DEFAULTS: dict[str, Any] = dict(_qpole.validate_env_config({}))


class CartPole(_compat.EnvBase):
    """CartPole with the Gymnasium 1.x API.

    Every parameter of qpole's env config is a keyword argument: ``gravity``,
    ``masscart``, ``masspole``, ``length`` (half the pole), ``force_mag``,
    ``tau``, ``kinematics_integrator`` ("euler" or "semi-implicit euler"),
    ``theta_threshold_radians``, ``x_threshold``, ``max_episode_steps``
    (truncation; ``None`` or 0: no limit; default 500 as CartPole-v1's
    TimeLimit), ``reset_low``/``reset_high`` and ``sutton_barto_reward``.
    A bad value raises ``qpole.Error`` (a ``ValueError``) naming it.

    ``render_mode="rgb_array"``: ``render()`` returns a 400 x 600 x 3 uint8
    frame in Gymnasium's geometry, drawn in C++.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, render_mode: str | None = None, **params: Any):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise _qpole.Error(
                f"render_mode = {render_mode!r}, must be None or 'rgb_array' ('human' is not supported)"
            )
        self.render_mode = render_mode
        self._core = _qpole.CartPoleCore(params)
        self._core.warn = _compat.warn
        # The bound C++ method directly: no Python frame per step.
        self.step = self._core.step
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
        self._np_random_seed = None

    # -- Gymnasium API ------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Returns (obs, info). ``seed`` reseeds the generator as Gymnasium's
        ``reset(seed)`` does (numpy's SeedSequence + PCG64, exactly); without
        it the generator continues. Before any seed the generator is seed 0's."""
        if options:
            raise _qpole.Error(
                f"options = {options!r}: qpole.CartPole takes no reset options; "
                "give reset_low/reset_high to the constructor"
            )
        obs = self._core.reset(seed)
        if seed is not None:
            self._np_random_seed = int(seed)
        return obs, {}

    def step(self, action):  # replaced per instance by the C++ method
        """Returns (obs, reward, terminated, truncated, info)."""
        return self._core.step(action)

    def render(self):
        """The current state drawn as a (400, 600, 3) uint8 frame with
        ``render_mode="rgb_array"``; warns and returns None without a render mode."""
        if self.render_mode is None:
            _compat.warn(
                "You are calling render method without specifying any render mode. "
                'You can specify the render_mode at initialization, e.g. qpole.CartPole(render_mode="rgb_array")'
            )
            return None
        return self._core.render()

    def close(self):
        """Does nothing (the env holds no resources); there for the Gymnasium API."""
        pass

    # -- state and generator -------------------------------------------------
    @property
    def state(self) -> np.ndarray:
        """(x, x_dot, theta, theta_dot) as float64 (a copy); assignable."""
        return self._core.state

    @state.setter
    def state(self, value) -> None:
        self._core.state = value

    @property
    def np_random(self) -> np.random.Generator:
        """A numpy Generator in the env's current generator state (a snapshot:
        drawing from it does not advance the env; assign one to set it)."""
        state, inc, has_uint32, uinteger = self._core.rng_state()
        bg = np.random.PCG64()
        bg.state = {
            "bit_generator": "PCG64",
            "state": {"state": state, "inc": inc},
            "has_uint32": int(has_uint32),
            "uinteger": uinteger,
        }
        return np.random.Generator(bg)

    @np_random.setter
    def np_random(self, value: np.random.Generator) -> None:
        s = value.bit_generator.state
        if s.get("bit_generator") != "PCG64":
            raise _qpole.Error(f"np_random: a {s.get('bit_generator')} generator, must be PCG64")
        self._core.set_rng_state(s["state"]["state"], s["state"]["inc"], bool(s["has_uint32"]), s["uinteger"])
        self._np_random_seed = -1

    # gymnasium.Env keeps its generator in _np_random (its env checker reads
    # it): here it is the same view of the C++ generator.
    @property
    def _np_random(self) -> np.random.Generator:
        return self.np_random

    @_np_random.setter
    def _np_random(self, value) -> None:
        if value is not None:
            self.np_random = value

    @property
    def np_random_seed(self) -> int:
        """The seed of the last seeded reset (-1 when unknown), as Gymnasium's."""
        return -1 if self._np_random_seed is None else self._np_random_seed

    @property
    def elapsed_steps(self) -> int:
        """Steps since the last reset (what ``max_episode_steps`` truncates on)."""
        return self._core.elapsed_steps

    def __repr__(self):
        return f"<qpole.CartPole{'' if self.spec is None else ' ' + str(self.spec.id)}>"

    def __getstate__(self):
        raise TypeError("qpole.CartPole cannot be pickled; create it again in the other process")


def _gymnasium_entry(**kwargs):
    """gymnasium.make's entry point: the time limit is gymnasium's TimeLimit
    (the registered max_episode_steps), as for Gymnasium's own CartPole."""
    kwargs.setdefault("max_episode_steps", None)
    return CartPole(**kwargs)


_gymnasium_entry.metadata = CartPole.metadata  # type: ignore[attr-defined]
