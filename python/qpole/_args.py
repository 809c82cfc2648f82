"""Argument checks for the Python API: each raises ``qpole.Error`` naming the
argument, the value given and what is allowed, as the CLI's messages do, so
that no pybind11 conversion error (a C++ signature) reaches the user."""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from . import _qpole


def _fail(name: str, value: Any, allowed: str):
    raise _qpole.Error(f"{name} = {value!r}, must be {allowed}")


def integer(name: str, value: Any, minimum: int | None = None, allow_none: bool = False,
            maximum: int | None = None) -> int | None:
    """A Python or numpy integer (not a bool) in [minimum, maximum], as an int."""
    if value is None and allow_none:
        return None
    if maximum is None:
        allowed = "an integer" + ("" if minimum is None else f" >= {minimum}")
    else:
        allowed = f"an integer in [{minimum}, {maximum}]"
    allowed += " or None" if allow_none else ""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        _fail(name, value, allowed)
    v = int(value)
    if (minimum is not None and v < minimum) or (maximum is not None and v > maximum):
        _fail(name, value, allowed)
    return v


INT64_MAX = 2**63 - 1
INT32_MAX = 2**31 - 1


def boolean(name: str, value: Any) -> bool:
    """True or False (a Python or numpy bool)."""
    if not isinstance(value, (bool, np.bool_)):
        _fail(name, value, "True or False")
    return bool(value)


def path(name: str, value: Any, allow_none: bool = False) -> str | None:
    """A str or os.PathLike, as a str."""
    if value is None and allow_none:
        return None
    if not isinstance(value, (str, os.PathLike)):
        _fail(name, value, "a path (str or os.PathLike)" + (" or None" if allow_none else ""))
    return os.fspath(value)


def number(name: str, value: Any) -> float:
    """A real number (int, float or numpy scalar; not a bool or str), as a float."""
    if isinstance(value, (bool, np.bool_, str, bytes)) or not isinstance(value, (int, float, np.integer, np.floating)):
        _fail(name, value, "a number")
    return float(value)


def request(cls: Any, **fields: Any) -> Any:
    """A job request of the C++ core (``_qpole.SweepRequest`` and the like)
    with these fields set; a path given as None is left empty (the job's
    default)."""
    r = cls()
    for name, value in fields.items():
        if value is not None:
            setattr(r, name, value)
    return r
