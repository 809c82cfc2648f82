# mypy: warn-unused-ignores=False
# Type stubs of qpole.env (python/qpole/env.py). With gymnasium importable,
# CartPole is a gymnasium.Env and its spaces are gymnasium.spaces, at run time
# and to type checkers, so TimeLimit(qpole.CartPole(), N) and a function
# returning gymnasium.Env type-check. Without gymnasium (optional) the import
# below is Any, and so are the base class and the spaces' types; qpole's own
# methods keep their types either way. The two ignores (and the inline
# option above) are for that case only: mypy finds nothing to ignore when
# gymnasium is there.
from typing import Any, Literal

import gymnasium  # type: ignore[import]
import numpy as np
from numpy.typing import ArrayLike, NDArray

ENV_DEFAULTS: dict[str, Any]

class CartPole(gymnasium.Env[NDArray[np.float32], np.int64]):  # type: ignore[misc]
    metadata: dict[str, Any]
    render_mode: Literal["rgb_array"] | None
    spec: Any
    observation_space: gymnasium.spaces.Box  # qpole.spaces.Box without gymnasium
    action_space: gymnasium.spaces.Discrete  # qpole.spaces.Discrete without gymnasium
    gravity: float
    masscart: float
    masspole: float
    length: float
    force_mag: float
    tau: float
    kinematics_integrator: str
    theta_threshold_radians: float
    x_threshold: float
    max_episode_steps: int | None  # None: no time limit (the default)
    reset_low: float
    reset_high: float
    sutton_barto_reward: bool
    total_mass: float
    polemass_length: float
    def __init__(
        self,
        render_mode: Literal["rgb_array"] | None = ...,
        *,
        trig: Literal["libm", "numpy"] = ...,  # where cos and sin come from
        gravity: float = ...,
        masscart: float = ...,
        masspole: float = ...,
        length: float = ...,
        force_mag: float = ...,
        tau: float = ...,
        kinematics_integrator: Literal["euler", "semi-implicit euler"] = ...,
        theta_threshold_radians: float = ...,
        x_threshold: float = ...,
        max_episode_steps: int | None = ...,
        reset_low: float = ...,
        reset_high: float = ...,
        sutton_barto_reward: bool = ...,
    ) -> None: ...
    # options: {"low": l, "high": h} (numbers) replace the reset range; other
    # keys are ignored, as by Gymnasium's CartPole.
    def reset(
        self, *, seed: int | None = ..., options: dict[str, Any] | None = ...
    ) -> tuple[NDArray[np.float32], dict[str, Any]]: ...
    def step(
        self, action: int | np.integer[Any]
    ) -> tuple[NDArray[np.float32], float, bool, bool, dict[str, Any]]: ...
    def render(self) -> NDArray[np.uint8] | None: ...
    def close(self) -> None: ...
    @property
    def unwrapped(self) -> CartPole: ...
    @property
    def state(self) -> NDArray[np.float64]: ...
    @state.setter
    def state(self, value: ArrayLike) -> None: ...
    @property
    def np_random(self) -> np.random.Generator: ...
    @np_random.setter
    def np_random(self, value: np.random.Generator) -> None: ...
    @property
    def np_random_seed(self) -> int: ...
    @property
    def trig(self) -> Literal["libm", "numpy"]: ...
    @property
    def elapsed_steps(self) -> int: ...
    def __enter__(self) -> CartPole: ...
    def __exit__(self, *args: object) -> bool: ...
