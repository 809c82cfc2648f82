# mypy: warn-unused-ignores=False
# Type stubs of qpole.vector (python/qpole/vector.py). With gymnasium
# importable, CartPole is a gymnasium.vector.VectorEnv and its spaces are
# gymnasium.spaces, at run time and to type checkers; without it they are
# Any (see env.pyi for the ignores).
from typing import Any, Literal

import gymnasium  # type: ignore[import]
import gymnasium.vector  # type: ignore[import]
import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["CartPole"]

# list[int] as well: list is invariant, and a list[int] is a fine seed list.
_Seeds = int | list[int] | list[int | None] | tuple[int | None, ...] | None

class CartPole(gymnasium.vector.VectorEnv[NDArray[np.float32], NDArray[np.int64], NDArray[Any]]):  # type: ignore[misc]
    metadata: dict[str, Any]
    render_mode: Literal["rgb_array"] | None
    num_envs: int
    closed: bool
    # qpole.spaces' Box, Discrete and MultiDiscrete without gymnasium
    single_observation_space: gymnasium.spaces.Box
    single_action_space: gymnasium.spaces.Discrete
    observation_space: gymnasium.spaces.Box
    action_space: gymnasium.spaces.MultiDiscrete
    gravity: float
    masscart: float
    masspole: float
    length: float
    force_mag: float
    tau: float
    kinematics_integrator: str
    theta_threshold_radians: float
    x_threshold: float
    max_episode_steps: int | None  # 500 by default, as CartPoleVectorEnv; None: no limit
    reset_low: float
    reset_high: float
    sutton_barto_reward: bool
    def __init__(
        self,
        num_envs: int = ...,
        render_mode: Literal["rgb_array"] | None = ...,
        threads: int = ...,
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
    # seed: an int seeds sub-environment i with seed + i; a list or tuple (not
    # any sequence: a numpy array is refused) gives one seed or None each.
    # options: "low"/"high" as the scalar env's, "reset_mask" (a bool array)
    # resets only those sub-environments; other keys are ignored.
    def reset(
        self, *, seed: _Seeds = ..., options: dict[str, Any] | None = ...
    ) -> tuple[NDArray[np.float32], dict[str, Any]]: ...
    def step(
        self, actions: ArrayLike
    ) -> tuple[NDArray[np.float32], NDArray[np.float32], NDArray[np.bool_], NDArray[np.bool_], dict[str, Any]]: ...
    # One frame per sub-environment (None each before the first reset); None
    # without a render mode.
    # (A None frame is outside gymnasium's RenderFrame, hence the ignore.)
    def render(self) -> tuple[NDArray[np.uint8] | None, ...] | None: ...  # type: ignore[override]
    @property
    def state(self) -> NDArray[np.float64]: ...
    @state.setter
    def state(self, value: ArrayLike) -> None: ...
    @property
    def np_random_seed(self) -> int: ...
    @property
    def trig(self) -> Literal["libm", "numpy"]: ...
    def close(self, **kwargs: Any) -> None: ...
