"""Rendering: rgb_array frames in Gymnasium's geometry, the pole's pixels
moving with theta, and animations of a trained policy (qpole render)."""

import shutil
import subprocess

import numpy as np
import pytest

import qpole
from conftest import QPOLE_BINARY, SOURCE_DIR

POLE = np.array([202, 152, 101], dtype=np.uint8)


def pole_columns(frame, row):
    return np.nonzero(np.all(frame[row] == POLE, axis=1))[0]


def test_frame_shape_and_geometry():
    env = qpole.CartPole(render_mode="rgb_array")
    env.reset(seed=0)
    env.state = [0.0, 0.0, 0.0, 0.0]
    f = env.render()
    assert f.shape == (400, 600, 3) and f.dtype == np.uint8
    assert np.all(f[299] == 0)  # the track
    cols = pole_columns(f, 200)
    assert len(cols) == 10 and abs(cols.mean() - 299.5) < 0.01
    assert np.all(f[0, 0] == 255)


def test_pole_pixels_move_with_theta():
    env = qpole.CartPole(render_mode="rgb_array")
    env.reset(seed=0)
    centres = []
    for theta in (-0.2, 0.0, 0.2):
        env.state = [0.0, 0.0, theta, 0.0]
        centres.append(pole_columns(env.render(), 192).mean())
    assert centres[0] < centres[1] - 15 and centres[2] > centres[1] + 15
    env.state = [1.0, 0.0, 0.0, 0.0]
    assert abs(pole_columns(env.render(), 200).mean() - (299.5 + 125)) < 0.01


def test_render_without_mode_warns_and_returns_none():
    env = qpole.CartPole()
    env.reset(seed=0)
    with pytest.warns(UserWarning):
        assert env.render() is None


def test_vector_render():
    v = qpole.vector.CartPole(2, render_mode="rgb_array")
    v.reset(seed=0)
    frames = v.render()
    assert len(frames) == 2 and frames[0].shape == (400, 600, 3)


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("render") / "run"
    qpole.train(SOURCE_DIR / "configs" / "seed" / "dqn.toml", set={"dqn.episodes": 15, "output.figures": False,
                "eval.episodes": 1}, out=d, quiet=True)
    return d


def test_policy_render_html_svg_and_cli(run_dir, tmp_path):
    policy = qpole.load(run_dir).policy()
    eps = policy.render(tmp_path / "a.html", episodes=2)
    assert len(eps) == 2 and eps[0]["states"].shape[1] == 4
    assert len(eps[0]["actions"]) + 1 == len(eps[0]["states"])
    html = (tmp_path / "a.html").read_text()
    assert "<canvas" in html and "http" not in html.replace("http://www.w3.org", "")
    r = subprocess.run([QPOLE_BINARY, "render", str(run_dir), "--out", str(tmp_path / "b.svg"), "--episodes", "2"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "animateTransform" in (tmp_path / "b.svg").read_text()
    r = subprocess.run([QPOLE_BINARY, "render", str(run_dir), "--out", str(tmp_path / "c.png")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and ".gif, .mp4, .html or .svg" in r.stderr
    assert not (tmp_path / "c.png").exists()


@pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="ffmpeg not installed (scripts/deps.sh installs it)")
def test_cli_render_gif_and_mp4(run_dir, tmp_path):
    for ext, magic in (("gif", b"GIF89a"), ("mp4", b"ftyp")):
        out = tmp_path / f"a.{ext}"
        r = subprocess.run([QPOLE_BINARY, "render", str(run_dir), "--out", str(out)], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        assert magic in out.read_bytes()[:12]
