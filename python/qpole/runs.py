"""Training runs from Python: ``qpole.train`` runs exactly what ``qpole
train`` runs (the same run directory, byte for byte), ``qpole.load`` opens
a run directory, ``Run.policy()`` loads its greedy policy."""

from __future__ import annotations

import json
import os
import sys
import tomllib
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from . import _qpole
from ._tables import read_csv


def _forward_stderr() -> bool:
    """True when Python's sys.stderr is not fd 2 (a notebook): the C++
    progress display is then copied to sys.stderr."""
    try:
        return sys.stderr.fileno() != 2
    except (AttributeError, OSError, ValueError):
        return True


def _format_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def _set_list(set: Mapping[str, Any] | list[str] | None) -> list[str]:
    if set is None:
        return []
    if isinstance(set, Mapping):
        return [f"{k}={_format_value(v)}" for k, v in set.items()]
    return [str(s) for s in set]


def train(
    config: str | os.PathLike | None = None,
    set: Mapping[str, Any] | list[str] | None = None,
    seed: int | None = None,
    out: str | os.PathLike | None = None,
    *,
    resume: bool | str | os.PathLike = False,
    quiet: bool = False,
) -> "Run":
    """Trains an agent and writes a run directory; returns its ``Run``.

    The same as ``qpole train CONFIG --set k=v ... --seed N --out OUT``:
    ``set`` maps config keys to values (or is a list of "key=value"), ``out``
    defaults to ``runs/<config>-seed<N>``. ``resume=True`` continues the
    unfinished run in ``out`` (``resume=RUN_DIR`` also works) exactly as
    ``qpole train --resume``. The progress display goes to stderr (or to the
    notebook). Ctrl-C stops after writing a checkpoint and raises
    ``KeyboardInterrupt``. A bad key or value raises ``qpole.Error`` with the
    CLI's message.
    """
    if resume:
        run_dir = out if resume is True else resume
        if run_dir is None:
            raise _qpole.Error("resume=True needs out=RUN_DIR (the unfinished run)")
        if config is not None or set or seed is not None:
            raise _qpole.Error("resume takes the run directory's own config.toml; do not give config, set or seed with it")
        r = _qpole.train("", [], None, "", os.fspath(run_dir), quiet, _forward_stderr())
    else:
        if config is None:
            raise _qpole.Error("train needs a config file, e.g. configs/seed/dqn.toml")
        r = _qpole.train(os.fspath(config), _set_list(set), seed, "" if out is None else os.fspath(out), "", quiet, _forward_stderr())
    return Run(r["dir"])


def load(run_dir: str | os.PathLike) -> "Run":
    """Opens a run directory written by ``qpole train`` or ``qpole.train``."""
    return Run(run_dir)


class Policy:
    """A trained greedy policy: ``act(obs)`` for one observation (4,) -> int or
    a batch (N, 4) -> int64 (N,); ``q_values(obs)`` -> (2,) or (N, 2)."""

    def __init__(self, run_dir: str | os.PathLike, final: bool = False):
        self._core = _qpole.Policy(Path(run_dir), final)
        self.run_dir = Path(run_dir)

    @property
    def which(self) -> str:
        """"best" (kept by periodic evaluation) or "final"."""
        return self._core.which

    @property
    def num_actions(self) -> int:
        """The number of actions (2 for CartPole)."""
        return self._core.num_actions

    def act(self, obs):
        """The greedy action: an int for one observation (4,), an int64 array
        (N,) for a batch (N, 4)."""
        return self._core.act(obs)

    def __call__(self, obs):
        """``policy(obs)``: the same as ``act(obs)``."""
        return self._core.act(obs)

    def q_values(self, obs) -> np.ndarray:
        """The network's action values, float64: (num_actions,) for one
        observation, (N, num_actions) for a batch."""
        return self._core.q_values(obs)

    def evaluate(self, episodes: int | None = None, seed: int | None = None) -> dict:
        """Greedy evaluation as ``qpole eval`` (the run's eval settings by default):
        dict with episodes, seed, mean, std, min, max, returns."""
        return self._core.evaluate(episodes, seed)

    def record(self, episodes: int = 1, seed: int | None = None) -> list[dict]:
        """Greedy episodes: per episode, states (T+1, 4), actions (T,), returns (T,)."""
        return self._core.record(episodes, seed, "", 50)

    def render(self, out: str | os.PathLike, episodes: int = 1, seed: int | None = None, fps: int = 50) -> list[dict]:
        """Writes an animation as ``qpole render`` does (.gif, .mp4, .html, .svg)."""
        return self._core.record(episodes, seed, os.fspath(out), fps)

    def __repr__(self):
        return f"<qpole.Policy {self.which} of {self.run_dir}>"


class Run:
    """A run directory: ``config`` (the resolved config as a dict), ``summary``
    (dict), ``episodes`` and ``eval`` (DataFrame with pandas, else a numpy
    structured array), ``policy()``."""

    def __init__(self, run_dir: str | os.PathLike):
        self.dir = Path(run_dir)
        if not (self.dir / "config.toml").is_file():
            raise _qpole.Error(f"{self.dir}: not a run directory (no config.toml)")

    @property
    def config(self) -> dict:
        """The run's resolved config.toml as a dict (sections as nested dicts)."""
        with open(self.dir / "config.toml", "rb") as f:
            return tomllib.load(f)

    @property
    def finished(self) -> bool:
        """Whether the run finished (it wrote summary.json)."""
        return (self.dir / "summary.json").is_file()

    @property
    def summary(self) -> dict:
        """summary.json as a dict; raises ``qpole.Error`` for an unfinished run."""
        path = self.dir / "summary.json"
        if not path.is_file():
            raise _qpole.Error(f"{path} does not exist: the run is unfinished (resume it with qpole.train(resume=True, out=...))")
        with open(path) as f:
            return json.load(f)

    def _table(self, name: str, as_frame: bool | None):
        path = self.dir / name
        if not path.is_file():
            raise _qpole.Error(f"{path} does not exist")
        return read_csv(path, as_frame)

    @property
    def episodes(self):
        """episodes.csv: one row per training episode."""
        return self._table("episodes.csv", None)

    @property
    def eval(self):
        """Greedy evaluations during training (DQN with dqn.eval_every)."""
        return self._table("eval.csv", None)

    def table(self, name: str, as_frame: bool | None = None):
        """Any CSV of the run (e.g. "targets.csv"); ``as_frame=False`` for numpy."""
        return self._table(name, as_frame)

    def policy(self, final: bool = False) -> Policy:
        """The network the run keeps as its result (the best-evaluated one when
        it kept one); ``final=True``: the network when training stopped."""
        return Policy(self.dir, final)

    def __repr__(self):
        return f"<qpole.Run {self.dir}{'' if self.finished else ' (unfinished)'}>"
