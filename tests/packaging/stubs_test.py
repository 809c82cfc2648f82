"""qpole's typed signatures (python/qpole/*.pyi, py.typed) and docstrings.

Run by CTest as python_stubs_test with PYTHONPATH=<build>/python, the
assembled package (stubs and py.typed included). Needs Debian's mypy; the
mypy tests skip, saying so, without it.
  * mypy --strict accepts the stubs and a typed user script (typed_user.py),
    which then runs: the stubs describe the package as it behaves;
  * mypy reports exactly the marked mistakes of typed_user_errors.py: the
    stubs are what mypy reads (not Any), and they refuse what qpole refuses;
  * stubtest finds no difference between the stubs and the runtime package;
  * every public name has a docstring.
"""

from __future__ import annotations

import inspect
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
SOURCE_DIR = Path(os.environ.get("QPOLE_SOURCE_DIR", HERE.parents[1]))
PACKAGE_ROOT = Path(os.environ["QPOLE_PACKAGE_ROOT"]) if "QPOLE_PACKAGE_ROOT" in os.environ else None
MYPY = shutil.which("mypy")
needs_mypy = pytest.mark.skipif(MYPY is None, reason="mypy not installed (Debian: apt-get install mypy)")
needs_package = pytest.mark.skipif(PACKAGE_ROOT is None, reason="QPOLE_PACKAGE_ROOT not set (CTest sets it)")

def mypy(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = dict(os.environ, MYPYPATH=str(PACKAGE_ROOT))
    return subprocess.run([MYPY, "--strict", "--no-incremental", "--cache-dir", os.devnull, *args],
                          capture_output=True, text=True, cwd=cwd, env=env, timeout=600)


@needs_mypy
@needs_package
def test_stubs_pass_mypy_strict(tmp_path):
    package = PACKAGE_ROOT / "qpole"
    files = sorted(str(p) for p in package.glob("*.pyi")) + [str(package / "_data.py"), str(package / "_cli.py")]
    assert len(files) >= 9, files
    assert (package / "py.typed").is_file(), "py.typed is missing from the assembled package"
    r = mypy(*files, cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr


@needs_mypy
@needs_package
def test_typed_user_script_type_checks_and_runs(tmp_path):
    script = HERE / "typed_user.py"
    r = mypy(str(script), cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    run = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr


@needs_mypy
@needs_package
def test_mypy_reports_exactly_the_marked_mistakes(tmp_path):
    script = HERE / "typed_user_errors.py"
    marked = {i for i, line in enumerate(script.read_text().splitlines(), 1) if line.endswith("# error")}
    assert len(marked) >= 10
    r = mypy(str(script), cwd=tmp_path)
    reported = {int(m.group(1)) for m in re.finditer(r"typed_user_errors\.py:(\d+): error:", r.stdout)}
    assert reported == marked, (
        f"not reported: {sorted(marked - reported)}; reported but not marked: {sorted(reported - marked)}\n"
        + r.stdout
    )


@needs_mypy
@needs_package
def test_stubtest_finds_no_difference_from_the_runtime(tmp_path):
    # stubtest finds the package (stubs and runtime) on PYTHONPATH, and checks
    # its submodules too.
    r = subprocess.run([sys.executable, "-m", "mypy.stubtest", "--concise",
                        "--mypy-config-file", str(HERE / "stubtest_mypy.ini"),
                        "--allowlist", str(HERE / "stubtest_allowlist.txt"), "qpole"],
                       capture_output=True, text=True, cwd=tmp_path, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr


def _public_members(cls):
    for name, value in vars(cls).items():
        if name.startswith("_") and name not in ("__init__", "__call__"):
            continue
        if name == "__init__":
            continue  # documented by the class docstring
        if isinstance(value, property):
            yield name, value.fget
        elif inspect.isfunction(value) or isinstance(value, (staticmethod, classmethod)):
            yield name, value


def test_every_public_name_has_a_docstring():
    import qpole
    import qpole.spaces
    import qpole.vector

    missing = []
    names = [(f"qpole.{n}", getattr(qpole, n)) for n in qpole.__all__]
    names += [(f"qpole.vector.{n}", getattr(qpole.vector, n)) for n in qpole.vector.__all__]
    names += [(f"qpole.spaces.{n}", getattr(qpole.spaces, n)) for n in ("Space", "Box", "Discrete", "MultiDiscrete")]
    data = (dict, bool, str, int)
    for label, obj in names:
        if isinstance(obj, data):
            continue  # data: documented in the module docstring and docs/api
        if not (inspect.getdoc(obj) or "").strip():
            missing.append(label)
        if inspect.isclass(obj) and obj.__module__.startswith("qpole"):
            for name, member in _public_members(obj):
                if not (getattr(member, "__doc__", None) or "").strip():
                    missing.append(f"{label}.{name}")
    assert not missing, f"public names without a docstring: {missing}"
