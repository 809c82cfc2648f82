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
