# Type stubs of qpole.studies (python/qpole/studies.py).
import os
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .runs import Run

_Path = str | os.PathLike[str]

def sweep(
    study: _Path,
    out: _Path | None = ...,
    jobs: int = ...,
    *,
    seeds: int = ...,
    quick: bool = ...,
    index: int | None = ...,
    quiet: bool = ...,
    decide: bool = ...,
    max_seeds: int = ...,
    claims: _Path | None = ...,
) -> Study: ...
def tune(space: _Path, out: _Path, jobs: int = ..., *, trials: int | None = ..., quiet: bool = ...) -> dict[str, Any]: ...
def aggregate(study_dir: _Path) -> dict[str, Any]: ...
def reproduce(
    out: _Path | None = ...,
    seeds: int = ...,
    jobs: int = ...,
    *,
    quick: bool = ...,
    only: list[str] | tuple[str, ...] | None = ...,
    studies: _Path | None = ...,
    report: bool = ...,
    quiet: bool = ...,
    decide: bool = ...,
    max_seeds: int = ...,
    claims: _Path | None = ...,
) -> dict[str, Any]: ...
def load_study(study_dir: _Path) -> Study: ...

class Study:
    dir: Path
    def __init__(self, study_dir: _Path) -> None: ...
    @property
    def info(self) -> dict[str, Any]: ...
    @property
    def name(self) -> str: ...
    # pandas.DataFrame when pandas is importable, else a numpy structured array.
    @property
    def summary(self) -> Any: ...
    @property
    def summary_json(self) -> dict[str, Any]: ...
    @property
    def curves(self) -> dict[str, NDArray[np.void]]: ...
    def runs(self) -> list[Run]: ...
