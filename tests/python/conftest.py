"""Shared set-up of the qpole pytest suite (run by CTest as python_test).

The package is imported from PYTHONPATH (CTest sets it to <build>/python).
Gymnasium 1.4.0 is looked for in ../shared/peers/gymnasium-1.4.0 beside the
source tree; tests that need it skip, saying why, where it is absent.
"""

import os
import subprocess
import sys
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("QPOLE_SOURCE_DIR", Path(__file__).resolve().parents[2]))
GYMNASIUM_DIR = SOURCE_DIR.parent / "shared" / "peers" / "gymnasium-1.4.0"
GOLDEN = SOURCE_DIR / "tests" / "data" / "cartpole_golden_public.json"
QPOLE_BINARY = os.environ.get("QPOLE_BINARY", str(SOURCE_DIR / "build" / "src" / "cli" / "qpole"))

if (GYMNASIUM_DIR / "gymnasium").is_dir() and str(GYMNASIUM_DIR) not in sys.path:
    sys.path.insert(0, str(GYMNASIUM_DIR))

try:
    import gymnasium  # noqa: F401

    HAVE_GYMNASIUM = True
    GYMNASIUM_REASON = ""
except ImportError as e:
    HAVE_GYMNASIUM = False
    GYMNASIUM_REASON = f"gymnasium not importable ({e}); expected it in {GYMNASIUM_DIR}"

needs_gymnasium = pytest.mark.skipif(not HAVE_GYMNASIUM, reason=GYMNASIUM_REASON)


def replay_golden_cases(**env_kwargs) -> int:
    """Replays every recorded Gymnasium trajectory of GOLDEN on a
    qpole.CartPole made with the case's parameters and `env_kwargs`,
    asserting states, observations, rewards and flags bit for bit; returns
    the number of steps checked."""
    import json

    import numpy as np
    import qpole

    checked = 0
    for case in json.loads(GOLDEN.read_text())["cases"]:
        env = qpole.CartPole(
            kinematics_integrator=case["integrator"],
            sutton_barto_reward=case["sutton_barto_reward"],
            reset_low=case["init_range"][0],
            reset_high=case["init_range"][1],
            max_episode_steps=500,  # the recordings' TimeLimit (gymnasium.make("CartPole-v1"))
            **env_kwargs,
        )
        env.reset(seed=case["id"])
        env.state = case["initial_state"]
        for s in case["steps"]:
            obs, reward, terminated, truncated, _ = env.step(s["action"])
            np.testing.assert_array_equal(env.state, np.array(s["state"]))
            np.testing.assert_array_equal(obs, np.array(s["obs"], dtype=np.float32))
            assert reward == s["reward"]
            assert terminated == s["terminated"] and truncated == s["truncated"]
            checked += 1
    return checked


def run_python(code: str, env_extra=None) -> subprocess.CompletedProcess:
    """Runs `code` in a fresh interpreter with this one's sys.path."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
    env.update(env_extra or {})
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300)
