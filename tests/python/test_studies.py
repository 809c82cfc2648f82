"""qpole.sweep / load_study: the CLI's study directory, read back as tables."""

import filecmp
import subprocess

import numpy as np

import qpole
from conftest import QPOLE_BINARY, SOURCE_DIR

STUDY = """
[study]
name = "py_alpha"
description = "pytest: tabular alpha"
base = "{base}"
seed = 3
seeds = 2
[set]
"tabular.episodes" = 60
"output.figures" = false
"eval.episodes" = 2
[axes]
"tabular.alpha" = [0.1, 0.5]
"""


def test_sweep_equals_cli_and_loads(tmp_path):
    study = tmp_path / "study.toml"
    study.write_text(STUDY.format(base=SOURCE_DIR / "configs" / "seed" / "tabular.toml"))
    s = qpole.sweep(study, out=tmp_path / "py", jobs=2, quiet=True)
    r = subprocess.run([QPOLE_BINARY, "sweep", str(study), "--out", str(tmp_path / "cli"), "--jobs", "1", "-q"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    for f in ("summary.csv", "summary.json", "study.json"):
        assert filecmp.cmp(tmp_path / "py" / f, tmp_path / "cli" / f, shallow=False), f
    loaded = qpole.load_study(tmp_path / "cli")
    assert loaded.name == "py_alpha"
    table = qpole.read_csv(tmp_path / "cli" / "summary.csv", as_frame=False)
    assert len(table) > 0 and table.dtype.names
    curves = loaded.curves
    assert len(curves) == 2
    for c in curves.values():
        assert len(c) == 60
    assert len(loaded.runs()) == 4
    assert all(len(run.table("episodes.csv", as_frame=False)) == 60 for run in loaded.runs())
    assert s.info["fingerprint"] == loaded.info["fingerprint"]
    again = qpole.sweep(study, out=tmp_path / "py", quiet=True)  # resumable: nothing to do
    assert again.dir == s.dir


DECIDE_STUDY = """
[study]
name = "py_decide"
description = "pytest: seeds chosen by the data"
base = "{base}"
seed = 5
seeds = 10
[set]
"tabular.episodes" = 600
"eval.episodes" = 3
"tabular.bins" = [6, 6, 12, 12]
"output.figures" = false
[axes]
"tabular.alpha" = [0.1, 1.0]
"""

DECIDE_CLAIMS = """
[[claim]]
id = "py_decide_better"
text = "alpha 0.1 learns more than alpha 1.0"
study = "py_decide"
metric = "auc"
kind = "better"
point = { "tabular.alpha" = 0.1 }
other = { "tabular.alpha" = 1.0 }
"""


def test_sweep_decide_equals_cli(tmp_path):
    study = tmp_path / "study.toml"
    study.write_text(DECIDE_STUDY.format(base=SOURCE_DIR / "configs" / "seed" / "tabular.toml"))
    claims = tmp_path / "claims.toml"
    claims.write_text(DECIDE_CLAIMS)
    s = qpole.sweep(study, out=tmp_path / "py", jobs=2, quiet=True, decide=True, max_seeds=40, claims=claims)
    r = subprocess.run([QPOLE_BINARY, "sweep", str(study), "--out", str(tmp_path / "cli"), "--jobs", "1", "-q",
                        "--decide", "--max-seeds", "40", "--claims", str(claims)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    for f in ("decide.json", "summary.csv", "findings.json"):
        assert filecmp.cmp(tmp_path / "py" / f, tmp_path / "cli" / f, shallow=False), f
    # Decided at the first look: 10 seeds of each of the 2 points, no more.
    assert len(s.runs()) == 20
    assert '"looks": [' in (tmp_path / "py" / "decide.json").read_text()


def test_decide_options_are_checked(tmp_path):
    study = tmp_path / "study.toml"
    study.write_text(DECIDE_STUDY.format(base=SOURCE_DIR / "configs" / "seed" / "tabular.toml"))
    for kwargs, words in (
        (dict(max_seeds=40), "max_seeds is given without decide=True"),
        (dict(decide=True, index=0), "cannot be combined with index"),
        (dict(decide=True, max_seeds=5000), "5000 is out of range"),
    ):
        try:
            qpole.sweep(study, out=tmp_path / "bad", quiet=True, **kwargs)
        except qpole.Error as e:
            assert words in str(e), (kwargs, str(e))
        else:
            raise AssertionError(f"{kwargs} was accepted")
    try:
        qpole.reproduce(out=tmp_path / "bad2", max_seeds=40, quiet=True)
    except qpole.Error as e:
        assert "max_seeds is given without decide=True" in str(e)
    else:
        raise AssertionError("reproduce(max_seeds=40) without decide was accepted")


def test_claims_that_do_not_fit_the_study_are_refused_before_running(tmp_path):
    # qpole.sweep(decide=True) and qpole.reproduce() check the claims against
    # the study before the first run, as the CLI does (verdicts/claims.h
    # CheckClaimsFitStudy): nothing is trained or written.
    studies = tmp_path / "studies"
    studies.mkdir()
    study = studies / "py_decide.toml"
    study.write_text(DECIDE_STUDY.format(base=SOURCE_DIR / "configs" / "seed" / "tabular.toml"))
    claims = tmp_path / "claims.toml"
    claims.write_text(DECIDE_CLAIMS.replace('"tabular.alpha" = 1.0 }', '"tabular.alpha" = 0.9 }'))
    words = "{ tabular.alpha = 0.9 } is no point of study 'py_decide'; did you mean { tabular.alpha = 1 }?"
    for run in (lambda: qpole.sweep(study, out=tmp_path / "bad", quiet=True, decide=True, claims=claims),
                lambda: qpole.reproduce(out=tmp_path / "bad", studies=studies, quiet=True, claims=claims),
                lambda: qpole.reproduce(out=tmp_path / "bad", studies=studies, quiet=True, claims=claims,
                                        decide=True)):
        try:
            run()
        except qpole.Error as e:
            assert words in str(e), str(e)
        else:
            raise AssertionError("a claim naming a point the study lacks was accepted")
        assert not (tmp_path / "bad").exists()
