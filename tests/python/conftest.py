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


def run_python(code: str, env_extra=None) -> subprocess.CompletedProcess:
    """Runs `code` in a fresh interpreter with this one's sys.path."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
    env.update(env_extra or {})
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300)
