"""python/examples/optuna_dqn.py: Optuna's seeded TPE over qpole.train finds
the same trials twice (skipped where optuna is not importable)."""

import json
import os
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR

pytest.importorskip("optuna")

EXAMPLE = SOURCE_DIR / "python" / "examples" / "optuna_dqn.py"
TINY = ["--trials", "3", "--steps", "300", "--seeds", "0", "1",
        "--set", "dqn.hidden=[16, 16]", "--set", "dqn.learning_starts=100",
        "--set", "dqn.buffer_size=1000", "--set", "dqn.eval_every=100",
        "--set", "dqn.eval_episodes=2", "--set", "eval.episodes=5"]


def run(out):
    r = subprocess.run([sys.executable, str(EXAMPLE), *TINY, "--out", str(out)],
                       capture_output=True, text=True, timeout=300, env=os.environ.copy())
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout.strip().splitlines()[-1])


def test_optuna_example_is_deterministic(tmp_path):
    a = run(tmp_path / "a")
    b = run(tmp_path / "b")
    assert a == b
    assert set(a["params"]) == {"dqn.learning_rate", "dqn.batch_size",
                                "dqn.target_update_interval", "dqn.exploration_fraction"}
    assert len(list((tmp_path / "a").iterdir())) == 3 * 2  # trials x seeds run directories
    assert 0 <= a["value"] <= 500
