"""Studies from Python: ``sweep`` (``qpole sweep``), ``aggregate``,
``reproduce`` (``qpole reproduce``), ``tune`` (``qpole tune``) and ``load_study``."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from . import _args
from . import _qpole
from ._tables import read_csv
from .runs import Run, _forward_stderr


def sweep(
    study: str | os.PathLike,
    out: str | os.PathLike | None = None,
    jobs: int = 0,
    *,
    seeds: int = 0,
    quick: bool = False,
    index: int | None = None,
    quiet: bool = False,
    decide: bool = False,
    max_seeds: int = 0,
    claims: str | os.PathLike | None = None,
) -> "Study":
    """Runs a study file as ``qpole sweep STUDY --out OUT --jobs N`` does
    (resumable; the same bytes for any ``jobs``); returns the ``Study``.
    ``jobs`` runs train in parallel; 0, the default, is one per core, as the
    CLI's default.

    ``decide=True`` is ``--decide``: seeds chosen by the data. The study runs
    at ``seeds`` (default 10) per point, then doubles them at planned looks
    while one of its claims (``claims``, default configs/claims.toml) is
    undecided, up to ``max_seeds`` (default 320), and writes the study's
    report.html and findings.json."""
    study = _args.path("study", study)
    out = _args.path("out", out, allow_none=True)
    jobs = _args.integer("jobs", jobs, minimum=0, maximum=_args.INT32_MAX)
    seeds = _args.integer("seeds", seeds, minimum=0, maximum=_args.INT64_MAX)
    index = _args.integer("index", index, minimum=0, allow_none=True, maximum=_args.INT64_MAX)
    max_seeds = _args.integer("max_seeds", max_seeds, minimum=0, maximum=_args.INT64_MAX)
    claims = _args.path("claims", claims, allow_none=True)
    r = _qpole.sweep(_args.request(_qpole.SweepRequest, study=study, out=out, jobs=jobs, seeds=seeds,
                                   quick=_args.boolean("quick", quick), index=index,
                                   progress=not _args.boolean("quiet", quiet),
                                   decide=_args.boolean("decide", decide), max_seeds=max_seeds,
                                   claims=claims), _forward_stderr())
    return Study(r["dir"])


def tune(space: str | os.PathLike, out: str | os.PathLike, jobs: int = 0, *, trials: int | None = None,
         quiet: bool = False) -> dict:
    """``qpole tune SPACE --out OUT --jobs N``: random search with successive
    halving, then the best and the base config on the held-out seeds
    (resumable; the same bytes for any ``jobs``). Returns ``OUT/tune.json``
    as a dict (trials, rungs, best, held-out results); the preset is
    ``OUT/best.toml``. ``jobs``: runs in parallel, 0 (the default) one per
    core, as the CLI's default. ``trials`` is ``--trials``: configs to draw
    instead of the space's ``tune.trials``; on an existing tuning, more than
    it has adds trials to it (the same bytes as a tuning that drew that many
    from the start)."""
    space = _args.path("space", space)
    out = _args.path("out", out)
    jobs = _args.integer("jobs", jobs, minimum=0, maximum=_args.INT32_MAX)
    trials = _args.integer("trials", trials, minimum=1, allow_none=True, maximum=_args.INT64_MAX)
    r = _qpole.tune(_args.request(_qpole.TuneRequest, space=space, out=out, jobs=jobs, trials=trials,
                                  progress=not _args.boolean("quiet", quiet)), _forward_stderr())
    return json.loads((Path(r["dir"]) / "tune.json").read_text())


def aggregate(study_dir: str | os.PathLike) -> dict:
    """``qpole aggregate DIR``: summary.csv/json and curves/ of finished runs."""
    return _qpole.aggregate(Path(_args.path("study_dir", study_dir)))


def reproduce(
    out: str | os.PathLike | None = None,
    seeds: int = 0,
    jobs: int = 0,
    *,
    quick: bool = False,
    only: list[str] | None = None,
    studies: str | os.PathLike | None = None,
    report: bool = True,
    quiet: bool = False,
    decide: bool = False,
    max_seeds: int = 0,
    claims: str | os.PathLike | None = None,
) -> dict:
    """``qpole reproduce``: every study of configs/studies/ into ``out`` and,
    unless ``report=False``, report.html. Returns what ran (dict).

    ``decide=True`` is ``--decide``: each study starts at ``seeds`` (default
    10) per point and doubles them at planned looks while one of its claims
    (``claims``, default configs/claims.toml) is undecided, up to
    ``max_seeds`` (default 320). ``jobs``: runs in parallel, 0 (the default)
    one per core, as the CLI's default."""
    out = _args.path("out", out, allow_none=True)
    seeds = _args.integer("seeds", seeds, minimum=0, maximum=_args.INT64_MAX)
    jobs = _args.integer("jobs", jobs, minimum=0, maximum=_args.INT32_MAX)
    studies = _args.path("studies", studies, allow_none=True)
    quick, report, quiet = (_args.boolean("quick", quick), _args.boolean("report", report),
                            _args.boolean("quiet", quiet))
    decide = _args.boolean("decide", decide)
    max_seeds = _args.integer("max_seeds", max_seeds, minimum=0, maximum=_args.INT64_MAX)
    claims = _args.path("claims", claims, allow_none=True)
    if only is not None and (not isinstance(only, (list, tuple)) or not all(isinstance(x, str) for x in only)):
        raise _qpole.Error(f"only = {only!r}, must be None or a list of study names")
    command = "qpole.reproduce(" + ", ".join(
        f"{k}={v!r}"
        for k, v in dict(out=out, seeds=seeds, jobs=jobs, quick=quick, only=only, decide=decide,
                         max_seeds=max_seeds, claims=claims).items()
        if v
    ) + ")"
    return _qpole.reproduce(_args.request(
        _qpole.ReproduceRequest, out=out, seeds=seeds, jobs=jobs, quick=quick, only=list(only or []),
        studies=studies, report=report, progress=not quiet, command=command, decide=decide,
        max_seeds=max_seeds, claims=claims,
    ), _forward_stderr())


def load_study(study_dir: str | os.PathLike) -> "Study":
    """Opens a study directory written by ``qpole sweep``."""
    return Study(_args.path("study_dir", study_dir))


class Study:
    """A study directory: ``info`` (study.json), ``summary`` (summary.csv as a
    DataFrame or structured array), ``curves`` ({point id: curve table}),
    ``runs()`` (finished ``Run`` objects)."""

    def __init__(self, study_dir: str | os.PathLike):
        self.dir = Path(study_dir)
        if not (self.dir / "study.json").is_file():
            raise _qpole.Error(f"{self.dir}: not a study directory (no study.json)")

    @property
    def info(self) -> dict:
        """study.json as a dict: the study's name, points and seeds."""
        with open(self.dir / "study.json") as f:
            return json.load(f)

    @property
    def name(self) -> str:
        """The study's name (from study.json)."""
        return self.info["name"]

    @property
    def summary(self):
        """summary.csv (one row per point) as a DataFrame with pandas, else a
        numpy structured array; raises ``qpole.Error`` before ``aggregate``."""
        path = self.dir / "summary.csv"
        if not path.is_file():
            raise _qpole.Error(f"{path} does not exist: run qpole.aggregate({str(self.dir)!r})")
        return read_csv(path)

    @property
    def summary_json(self) -> dict:
        """summary.json of the study as a dict."""
        with open(self.dir / "summary.json") as f:
            return json.load(f)

    @property
    def curves(self) -> dict:
        """{point id: numpy structured array of curves/<point>.csv}."""
        out = {}
        for p in sorted((self.dir / "curves").glob("*.csv")):
            out[p.stem] = read_csv(p, as_frame=False)
        return out

    def runs(self) -> list[Run]:
        """The finished runs of the study, in directory order."""
        return [Run(p) for p in sorted((self.dir / "runs").glob("*")) if (p / "summary.json").is_file()]

    def __repr__(self):
        return f"<qpole.Study {self.dir}>"
