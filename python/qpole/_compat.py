"""Whether gymnasium is importable, and the Env/space classes qpole builds on."""

from __future__ import annotations

import warnings

try:  # gymnasium is optional (Debian does not package it)
    import gymnasium as gymnasium  # noqa: F401
    from gymnasium import spaces as spaces
    from gymnasium.vector import VectorEnv as VectorEnvBase
    from gymnasium.vector.utils import batch_space as _batch_space

    EnvBase = gymnasium.Env
    HAVE_GYMNASIUM = True

    class ResetNeeded(gymnasium.error.ResetNeeded, RuntimeError):
        """step() before reset(): gymnasium.error.ResetNeeded (what Gymnasium's
        OrderEnforcing raises), and a RuntimeError."""

    def warn(message: str) -> None:
        gymnasium.logger.warn(message)

    def batch_space(space, n):
        return _batch_space(space, n)

except ImportError:  # pragma: no cover - exercised by the no-gymnasium test
    gymnasium = None
    from . import spaces as spaces  # type: ignore[no-redef]

    class EnvBase:  # type: ignore[no-redef]
        """Stand-in for gymnasium.Env: the same attributes, no behaviour."""

        metadata: dict = {"render_modes": []}
        render_mode = None
        spec = None

        @property
        def unwrapped(self):
            return self

        def close(self):
            pass

        def __enter__(self):
            return self

        def __exit__(self, *args):
            self.close()
            return False

    class VectorEnvBase(EnvBase):  # type: ignore[no-redef]
        """Stand-in for gymnasium.vector.VectorEnv."""

    HAVE_GYMNASIUM = False

    class ResetNeeded(RuntimeError):  # type: ignore[no-redef]
        """step() before reset() (gymnasium.error.ResetNeeded with gymnasium)."""

    def warn(message: str) -> None:
        warnings.warn(message, stacklevel=3)

    def batch_space(space, n):
        if isinstance(space, spaces.Discrete):
            from .spaces import MultiDiscrete

            return MultiDiscrete(np.full((n,), space.n, dtype=space.dtype), start=np.full((n,), space.start))
        return spaces.Box(
            np.broadcast_to(space.low, (n,) + space.shape),
            np.broadcast_to(space.high, (n,) + space.shape),
            dtype=space.dtype,
        )

    import numpy as np
