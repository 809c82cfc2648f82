"""qpole.tune: the CLI's tuning directory, byte for byte."""

import filecmp
import subprocess

import qpole
from conftest import QPOLE_BINARY, SOURCE_DIR


def tiny_space(tmp_path, heldout_seeds="[7, 8, 9]"):
    """configs/tune/tiny.toml in tmp_path, its base made absolute."""
    space = tmp_path / "tiny.toml"
    text = (SOURCE_DIR / "configs" / "tune" / "tiny.toml").read_text()
    space.write_text(text.replace('base = "../tuned/dqn.toml"',
                                  f'base = "{SOURCE_DIR / "configs" / "tuned" / "dqn.toml"}"')
                     .replace("heldout_seeds = [7, 8, 9]", f"heldout_seeds = {heldout_seeds}"))
    return space


def test_tune_equals_cli(tmp_path):
    space = tiny_space(tmp_path)
    table = qpole.tune(space, tmp_path / "py", jobs=2, quiet=True)
    assert table["format"] == "qpole-tune/1"
    assert len(table["trials"]) == 4 and table["best"]["id"].startswith("t")
    assert len(table["heldout"]["best"]["values"]) == 3
    r = subprocess.run([QPOLE_BINARY, "tune", str(space), "--out", str(tmp_path / "cli"), "--jobs", "1", "-q"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    for f in ("best.toml", "tune.json"):
        assert filecmp.cmp(tmp_path / "py" / f, tmp_path / "cli" / f, shallow=False), f


def test_tune_refuses_overlapping_seeds(tmp_path):
    space = tiny_space(tmp_path, heldout_seeds="[7, 0]")
    try:
        qpole.tune(space, tmp_path / "out", quiet=True)
    except qpole.Error as e:
        assert "seed 0 is also a tuning seed" in str(e)
    else:
        raise AssertionError("overlapping held-out seeds were accepted")
    assert not (tmp_path / "out").exists()


def test_tune_trials_is_the_cli_trials_option(tmp_path):
    space = tiny_space(tmp_path, heldout_seeds="[]")
    for bad in (0, -1, 1.5, True):
        try:
            qpole.tune(space, tmp_path / "bad", trials=bad, quiet=True)
        except qpole.Error as e:
            assert "trials = " in str(e), str(e)
        else:
            raise AssertionError(f"trials={bad!r} was accepted")
    assert not (tmp_path / "bad").exists()
    table = qpole.tune(space, tmp_path / "py", jobs=2, trials=2, quiet=True)
    assert len(table["trials"]) == 2
    r = subprocess.run([QPOLE_BINARY, "tune", str(space), "--out", str(tmp_path / "cli"), "--jobs", "1",
                        "--trials", "2", "-q"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert filecmp.cmp(tmp_path / "py" / "tune.json", tmp_path / "cli" / "tune.json", shallow=False)
