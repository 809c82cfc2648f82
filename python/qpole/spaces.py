"""Gymnasium-like spaces for when gymnasium is not importable.

``Box`` and ``Discrete`` have the attributes and methods code usually reads
from ``gymnasium.spaces`` (``shape``, ``dtype``, ``low``, ``high``, ``n``,
``start``, ``sample``, ``contains``, ``seed``, ``np_random``). When gymnasium
is importable qpole uses ``gymnasium.spaces`` instead.
"""

from __future__ import annotations

import numpy as np


class Space:
    """The base of the spaces: a shape, a dtype and a generator seeded as
    gymnasium seeds its spaces."""

    def __init__(self, shape, dtype, seed=None):
        self._shape = None if shape is None else tuple(shape)
        self.dtype = None if dtype is None else np.dtype(dtype)
        self._np_random = None
        if seed is not None:
            self.seed(seed)

    @property
    def shape(self):
        """The shape of an element, a tuple (``()`` for Discrete)."""
        return self._shape

    @property
    def np_random(self) -> np.random.Generator:
        """The space's generator (seeded from OS entropy on first use when unseeded)."""
        if self._np_random is None:
            self.seed()
        return self._np_random

    def seed(self, seed: int | None = None):
        """Seeds the space's generator as gymnasium does: Generator(PCG64(seed))."""
        if seed is not None and (not isinstance(seed, (int, np.integer)) or seed < 0):
            raise ValueError(f"seed = {seed!r}, must be None or an integer >= 0")
        seq = np.random.SeedSequence(seed)
        self._np_random = np.random.Generator(np.random.PCG64(seq))
        return [int(seq.entropy)]

    def __contains__(self, x) -> bool:
        """``x in space``: the same as ``contains(x)``."""
        return self.contains(x)


class Discrete(Space):
    """{start, ..., start + n - 1}."""

    def __init__(self, n: int, seed=None, start: int = 0):
        if int(n) <= 0:
            raise ValueError(f"n = {n!r}, must be > 0")
        self.n = np.int64(n)
        self.start = np.int64(start)
        super().__init__((), np.int64, seed)

    def sample(self, mask=None, probability=None) -> np.int64:
        """A uniform draw from {start, ..., start + n - 1} (masks need gymnasium)."""
        if mask is not None or probability is not None:
            raise NotImplementedError("qpole.spaces.Discrete.sample: mask/probability need gymnasium")
        return self.start + self.np_random.integers(self.n)

    def contains(self, x) -> bool:
        """Whether ``x`` is an integer (or 0-d integer array) in the range."""
        if isinstance(x, (int, np.integer)):
            v = int(x)
        elif isinstance(x, np.ndarray) and x.shape == () and np.issubdtype(x.dtype, np.integer):
            v = int(x)
        else:
            return False
        return bool(self.start <= v < self.start + self.n)

    def __repr__(self):
        return f"Discrete({self.n})" if self.start == 0 else f"Discrete({self.n}, start={self.start})"

    def __eq__(self, other):
        return isinstance(other, Discrete) and self.n == other.n and self.start == other.start


class Box(Space):
    """A box in R^n: low <= x <= high elementwise (bounds may be infinite)."""

    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        dtype = np.dtype(dtype)
        if shape is None:
            shape = np.shape(low) if np.ndim(low) else np.shape(high)
        self.low = np.full(shape, low, dtype=dtype) if np.ndim(low) == 0 else np.asarray(low, dtype=dtype)
        self.high = np.full(shape, high, dtype=dtype) if np.ndim(high) == 0 else np.asarray(high, dtype=dtype)
        if self.low.shape != tuple(shape) or self.high.shape != tuple(shape):
            raise ValueError(f"low {self.low.shape} and high {self.high.shape} must have shape {tuple(shape)}")
        super().__init__(shape, dtype, seed)

    def is_bounded(self, manner: str = "both") -> bool:
        """Whether every bound is finite: ``manner`` "both", "below" or "above"."""
        below = bool(np.all(np.isfinite(self.low)))
        above = bool(np.all(np.isfinite(self.high)))
        return {"both": below and above, "below": below, "above": above}[manner]

    def sample(self, mask=None, probability=None) -> np.ndarray:
        """Uniform on bounded dimensions, normal / exponential on unbounded ones
        (as gymnasium's Box.sample)."""
        if mask is not None or probability is not None:
            raise NotImplementedError("qpole.spaces.Box.sample: masks need gymnasium")
        low, high = self.low.astype(np.float64), self.high.astype(np.float64)
        out = np.empty(self.shape)
        unb = ~np.isfinite(low) & ~np.isfinite(high)
        low_b = np.isfinite(low) & ~np.isfinite(high)
        upp_b = ~np.isfinite(low) & np.isfinite(high)
        bounded = np.isfinite(low) & np.isfinite(high)
        out[unb] = self.np_random.normal(size=unb[unb].shape)
        out[low_b] = self.np_random.exponential(size=low_b[low_b].shape) + low[low_b]
        out[upp_b] = high[upp_b] - self.np_random.exponential(size=upp_b[upp_b].shape)
        out[bounded] = self.np_random.uniform(low[bounded], high[bounded])
        return out.astype(self.dtype)

    def contains(self, x) -> bool:
        """Whether ``x`` has the box's shape, casts to its dtype and lies within the bounds."""
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (ValueError, TypeError):
                return False
        return bool(
            np.can_cast(x.dtype, self.dtype)
            and x.shape == self.shape
            and np.all(x >= self.low)
            and np.all(x <= self.high)
        )

    def __repr__(self):
        return f"Box({self.low}, {self.high}, {self.shape}, {self.dtype})"

    def __eq__(self, other):
        return (
            isinstance(other, Box)
            and self.shape == other.shape
            and self.dtype == other.dtype
            and np.array_equal(self.low, other.low)
            and np.array_equal(self.high, other.high)
        )


class MultiDiscrete(Space):
    """A vector of Discrete spaces (the action space of a vector env)."""

    def __init__(self, nvec, dtype=np.int64, seed=None, start=None):
        self.nvec = np.asarray(nvec, dtype=dtype)
        self.start = np.zeros_like(self.nvec) if start is None else np.asarray(start, dtype=dtype)
        super().__init__(self.nvec.shape, dtype, seed)

    def sample(self, mask=None, probability=None) -> np.ndarray:
        """One uniform draw per component (masks need gymnasium)."""
        if mask is not None or probability is not None:
            raise NotImplementedError("qpole.spaces.MultiDiscrete.sample: masks need gymnasium")
        return (self.np_random.random(self.nvec.shape) * self.nvec).astype(self.dtype) + self.start

    def contains(self, x) -> bool:
        """Whether ``x`` is an integer array of the space's shape within every component's range."""
        if isinstance(x, (list, tuple)):
            x = np.array(x)
        return bool(
            isinstance(x, np.ndarray)
            and x.shape == self.shape
            and np.issubdtype(x.dtype, np.integer)
            and np.all(self.start <= x)
            and np.all(x - self.start < self.nvec)
        )

    def __repr__(self):
        return f"MultiDiscrete({self.nvec})"

    def __eq__(self, other):
        return isinstance(other, MultiDiscrete) and np.array_equal(self.nvec, other.nvec)
