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

from . import _args
from . import _qpole
from . import _tables

# eval.csv's columns (DqnTrainer::LogFiles), for a run without one.
_EVAL_COLUMNS = {"env_steps": np.int64, "episodes": np.int64, "eval_mean": np.float64, "eval_std": np.float64}


def _forward_stderr() -> bool:
    """True when Python's sys.stderr is not fd 2 (a notebook): the C++
    progress display is then copied to sys.stderr."""
    try:
        return sys.stderr.fileno() != 2
    except (AttributeError, OSError, ValueError):
        return True


def _toml_value(key: str, v: Any) -> str:
    """A set= dict value as the text after "key=" on the CLI: bools, numbers
    (Python or numpy), lists/tuples/1-d arrays of them, and strings as TOML
    strings, so that "3" for a numeric key is refused as the string it is
    (the CLI's own text is the "key=value" form of set=)."""
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        i = int(v)
        if not -(2**63) <= i < 2**63:
            raise _qpole.Error(f"set[{key!r}] = {i}, must be an integer in [-2**63, 2**63) "
                               "(a 64-bit config integer)")
        return str(i)
    if isinstance(v, (float, np.floating)):
        f = float(v)
        return "nan" if f != f else ("inf" if f == float("inf") else "-inf" if f == float("-inf") else repr(f))
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)) or (isinstance(v, np.ndarray) and v.ndim == 1):
        return "[" + ", ".join(_toml_value(key, x) for x in v) + "]"
    raise _qpole.Error(f"set[{key!r}] = {v!r}, must be a bool, a number, a string or a list of those")


def _set_list(set: Mapping[str, Any] | list[str] | str | None) -> list[str]:
    """set= as the CLI's --set arguments: a mapping {key: value}, one
    "key=value" string, or a list/tuple of them."""
    if set is None:
        return []
    if isinstance(set, str):
        set = [set]
    if isinstance(set, Mapping):
        out = []
        for k, v in set.items():
            if not isinstance(k, str):
                raise _qpole.Error(f"set: key {k!r}, must be a config key string such as 'dqn.gamma'")
            out.append(f"{k}={_toml_value(k, v)}")
        return out
    if isinstance(set, (list, tuple)):
        for s in set:
            if not isinstance(s, str) or "=" not in s:
                raise _qpole.Error(f"set: item {s!r}, must be a 'key=value' string (or give set a dict)")
        return list(set)
    raise _qpole.Error(f"set = {set!r}, must be None, a dict {{key: value}}, a 'key=value' string or a list of them")


def train(
    config: str | os.PathLike | None = None,
    set: Mapping[str, Any] | list[str] | str | None = None,
    seed: int | None = None,
    out: str | os.PathLike | None = None,
    *,
    resume: bool | str | os.PathLike = False,
    quiet: bool = False,
) -> "Run":
    """Trains an agent and writes a run directory; returns its ``Run``.

    The same as ``qpole train CONFIG --set k=v ... --seed N --out OUT``:
    ``set`` maps config keys to values (bools, numbers, numpy scalars,
    strings, lists or tuples; a string is a string: ``{"dqn.gamma": "0.9"}``
    is refused), or is one "key=value" string or a list of them, read as
    the CLI reads ``--set``;
    ``out`` defaults to ``runs/<config>-seed<N>``. ``resume=True``
    continues the unfinished run in ``out`` (``resume=RUN_DIR`` also works)
    exactly as ``qpole train --resume``; with ``set``, as ``--resume --set``,
    it may change the run's budget and output keys (any other change is
    refused). The progress display goes to stderr (or to the notebook).
    Ctrl-C stops after writing a checkpoint and raises ``KeyboardInterrupt``.
    A bad argument, key or value raises ``qpole.Error`` naming it (for keys,
    the CLI's message).
    """
    sets = _set_list(set)
    seed = _args.integer("seed", seed, minimum=0, allow_none=True, maximum=_args.INT64_MAX)
    quiet = _args.boolean("quiet", quiet)
    out = _args.path("out", out, allow_none=True)
    if resume is not False and resume is not None:
        if resume is True:
            if out is None:
                raise _qpole.Error("resume=True needs out=RUN_DIR (the unfinished run)")
            run_dir = out
        else:
            run_dir = _args.path("resume", resume)
            if out is not None and os.path.abspath(out) != os.path.abspath(run_dir):
                raise _qpole.Error(f"resume = {run_dir!r} and out = {out!r}: give the run directory once")
        if config is not None:
            raise _qpole.Error(f"config = {config!r}: resume takes the run directory's own config.toml; "
                               "do not give config with it (set may change its budget and output keys)")
        r = _qpole.train(_args.request(_qpole.TrainRequest, sets=sets, seed=seed, resume=run_dir,
                                       progress=not quiet), _forward_stderr())
    else:
        if config is None:
            raise _qpole.Error("train needs a config file, e.g. configs/seed/dqn.toml")
        config = _args.path("config", config)
        r = _qpole.train(_args.request(_qpole.TrainRequest, config=config, sets=sets, seed=seed, out=out,
                                       progress=not quiet), _forward_stderr())
    return Run(r["dir"])


def load(run_dir: str | os.PathLike) -> "Run":
    """Opens a run directory written by ``qpole train`` or ``qpole.train``."""
    return Run(_args.path("run_dir", run_dir))


def _observations(obs) -> np.ndarray:
    """obs as float32, refusing values a policy cannot act on: NaN, infinities
    and finite values beyond float32's range (their cast is infinite). A
    network gives an arbitrary action for them (NaN Q-values pick action 0)."""
    try:
        values = np.asarray(obs)
        with np.errstate(over="ignore", invalid="ignore"):
            out = np.asarray(values, dtype=np.float32)
    except (TypeError, ValueError, OverflowError):
        raise _qpole.Error(f"obs = {obs!r}, must be an observation (4,) or a batch (N, 4) of numbers") from None
    # NaN is left to the C++ check (PyPolicy::RequireNoNan), which names it
    # in the same words.
    bad = np.flatnonzero(np.isinf(out))
    if bad.size:
        i = int(bad[0])
        value = float(values.reshape(-1)[i] if values.size == out.size else out.reshape(-1)[i])
        where = f"observation {i // 4} component {i % 4}" if out.ndim == 2 else f"observation component {i}"
        problem = "overflows float32" if np.isfinite(value) else "is infinite"
        raise _qpole.Error(f"{where} = {value!r} {problem}: a policy needs a real observation (finite float32 "
                           f"values, |x| <= {float(np.finfo(np.float32).max):.7g})")
    return out


class Policy:
    """A trained greedy policy: ``act(obs)`` for one observation (4,) -> int or
    a batch (N, 4) -> int64 (N,); ``q_values(obs)`` -> (2,) or (N, 2)."""

    def __init__(self, run_dir: str | os.PathLike, final: bool = False):
        run_dir = _args.path("run_dir", run_dir)
        self._core = _qpole.Policy(Path(run_dir), _args.boolean("final", final))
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
        (N,) for a batch (N, 4). Raises ``qpole.Error`` for an observation
        with a NaN, an infinity or a value beyond float32's range (a network
        would give an arbitrary action)."""
        return self._core.act(_observations(obs))

    def __call__(self, obs):
        """``policy(obs)``: the same as ``act(obs)``."""
        return self.act(obs)

    def q_values(self, obs) -> np.ndarray:
        """The network's action values, float64: (num_actions,) for one
        observation, (N, num_actions) for a batch."""
        return self._core.q_values(_observations(obs))

    def evaluate(self, episodes: int | None = None, seed: int | None = None) -> dict:
        """Greedy evaluation as ``qpole eval`` (the run's eval settings by default):
        dict with episodes, seed, mean, std, min, max, returns."""
        episodes = _args.integer("episodes", episodes, minimum=1, allow_none=True, maximum=_args.INT64_MAX)
        seed = _args.integer("seed", seed, minimum=0, allow_none=True, maximum=_args.INT64_MAX)
        return self._core.evaluate(episodes, seed)

    def record(self, episodes: int = 1, seed: int | None = None) -> list[dict]:
        """Greedy episodes: per episode, states (T+1, 4), actions (T,), returns (T,)."""
        episodes = _args.integer("episodes", episodes, minimum=1, maximum=_args.INT32_MAX)
        seed = _args.integer("seed", seed, minimum=0, allow_none=True, maximum=_args.INT64_MAX)
        return self._core.record(episodes, seed, "", 50)

    def render(self, out: str | os.PathLike, episodes: int = 1, seed: int | None = None, fps: int = 50) -> list[dict]:
        """Writes an animation as ``qpole render`` does (.gif, .mp4, .html, .svg)."""
        out = _args.path("out", out)
        episodes = _args.integer("episodes", episodes, minimum=1, maximum=_args.INT32_MAX)
        seed = _args.integer("seed", seed, minimum=0, allow_none=True, maximum=_args.INT64_MAX)
        fps = _args.integer("fps", fps, minimum=1, maximum=_args.INT32_MAX)
        return self._core.record(episodes, seed, out, fps)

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
        # episodes.csv writes its flags as 0/1; they read as bool.
        return _tables._read(path, as_frame, bools=("terminated", "truncated") if name == "episodes.csv" else ())

    @property
    def episodes(self):
        """episodes.csv: one row per training episode (``terminated`` and
        ``truncated`` as bool)."""
        return self._table("episodes.csv", None)

    @property
    def eval(self):
        """Greedy evaluations during training (DQN with dqn.eval_every > 0):
        columns env_steps, episodes, eval_mean, eval_std. A run without
        evaluations (tabular, or dqn.eval_every = 0) has no eval.csv: the
        table is then empty, with those columns."""
        if not (self.dir / "eval.csv").is_file():
            return _tables._empty(_EVAL_COLUMNS, None)
        return self._table("eval.csv", None)

    def table(self, name: str, as_frame: bool | None = None):
        """Any CSV of the run (e.g. "targets.csv"); ``as_frame=False`` for numpy."""
        if not isinstance(name, str):
            raise _qpole.Error(f"name = {name!r}, must be the name of a CSV file in the run directory")
        return self._table(name, as_frame)

    def policy(self, final: bool = False) -> Policy:
        """The network the run keeps as its result (the best-evaluated one when
        it kept one); ``final=True``: the network when training stopped."""
        return Policy(self.dir, final)

    def __repr__(self):
        return f"<qpole.Run {self.dir}{'' if self.finished else ' (unfinished)'}>"
