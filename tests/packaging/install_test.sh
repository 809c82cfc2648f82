#!/usr/bin/env bash
# `pip install .` and `python3 -m build` as a user runs them, offline, with
# Debian's pip, setuptools, venv and build (--no-build-isolation):
#   1. pip installs the source tree into a fresh venv (--system-site-packages,
#      for numpy): the module, metadata (pip show, importlib.metadata), the
#      stubs, configs/ (found by qpole.configs_dir() and by the C++ defaults
#      from a directory that has none) and the `qpole` command;
#   2. python3 -m build --wheel makes a wheel that installs into a second
#      venv and works there; --sdist makes an sdist holding the CMake build.
# Both reuse the CMake build directory BUILD_DIR (setup.py's QPOLE_BUILD_DIR),
# so nothing is compiled when it is up to date.
# Usage: install_test.sh SOURCE_DIR BUILD_DIR PYTHON
# Exits 77 (CTest: skipped), saying why, when a Debian package it needs is
# missing.
set -euo pipefail
src="$1"
build="$2"
python="$3"

missing=()
for m in venv pip setuptools wheel build; do
  "$python" -c "import $m" 2>/dev/null || missing+=("$m")
done
if [[ ${#missing[@]} -gt 0 ]]; then
  echo "SKIP: $python lacks the modules ${missing[*]} (scripts/deps.sh installs python3-venv python3-pip python3-setuptools python3-wheel python3-build)"
  exit 77
fi

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
export QPOLE_BUILD_DIR="$build"
# Only what is installed in each venv may be imported (CTest puts the build
# tree's package on PYTHONPATH for the other Python tests).
unset PYTHONPATH
export PIP_NO_INDEX=1 PIP_DISABLE_PIP_VERSION_CHECK=1 PYTHONDONTWRITEBYTECODE=1
version="$(sed -nE 's/^project\(qpole VERSION ([0-9.]+).*/\1/p' "$src/CMakeLists.txt")"
[[ -n "$version" ]] || { echo "FAIL: no project(qpole VERSION ...) in $src/CMakeLists.txt"; exit 1; }
fail=0
check() {  # check DESCRIPTION COMMAND...: runs it, reports FAIL with its output
  local what="$1"; shift
  local out
  if out="$("$@" 2>&1)"; then
    echo "ok: $what"
  else
    echo "FAIL: $what"; echo "$out" | tail -20 | sed 's/^/    /'; fail=1
  fi
}

# What every installed copy must do; run by the venv's python from an empty
# directory (so neither the source tree nor the build tree is on sys.path).
cat >"$tmp/installed.py" <<PY
import importlib.metadata, os, sys
from pathlib import Path
import numpy as np
import qpole
venv = Path(sys.prefix)
package = Path(qpole.__file__).parent
assert package.is_relative_to(venv), f"qpole imported from {package}, not from the venv {venv}"
assert importlib.metadata.version("qpole") == qpole.__version__ == "$version", \
    (importlib.metadata.version("qpole"), qpole.__version__, "$version")
for stub in ("py.typed", "__init__.pyi", "env.pyi", "vector.pyi", "spaces.pyi", "runs.pyi", "studies.pyi", "_qpole.pyi"):
    assert (package / stub).is_file(), f"{stub} is not installed in {package}"
configs = qpole.configs_dir()
assert configs == package / "configs" and not configs.is_symlink(), configs
assert (configs / "tuned" / "ddqn.toml").is_file() and len(list((configs / "studies").glob("*.toml"))) >= 10
env = qpole.CartPole()
obs, _ = env.reset(seed=0)
assert obs.dtype == np.float32 and obs.shape == (4,)
assert qpole.vector.CartPole(3).reset(seed=0)[0].shape == (3, 4)
# The C++ default (configs/studies) is the installed copy, found from here.
try:
    qpole.reproduce(out="out", only=["no_such_study"], report=False, quiet=True)
    raise AssertionError("reproduce(only=['no_such_study']) did not raise")
except qpole.Error as e:
    assert str(configs / "studies") in str(e), str(e)
print("installed qpole", qpole.__version__, "in", package)
PY

installed_checks() {  # installed_checks VENV LABEL
  local venv="$1" label="$2"
  mkdir -p "$tmp/cwd-$label"
  check "$label: import, metadata, stubs, configs" \
    bash -c "cd '$tmp/cwd-$label' && '$venv/bin/python' '$tmp/installed.py'"
  check "$label: pip show qpole" \
    bash -c "'$venv/bin/python' -m pip show qpole | grep -qx 'Version: $version'"
  check "$label: the qpole command is the CLI" \
    bash -c "cd '$tmp/cwd-$label' && diff <('$venv/bin/qpole' keys) <('$build/src/cli/qpole' keys)"
  check "$label: the CLI finds the installed configs/" \
    bash -c "cd '$tmp/cwd-$label' && ! '$venv/bin/qpole' reproduce --quick --only no_such_study --out out 2>err &&
             grep -qF \"\$('$venv/bin/python' -c 'import qpole; print(qpole.configs_dir())')/studies\" err"
}

# 1. pip install . into a venv.
"$python" -m venv --system-site-packages "$tmp/venv"
started=$SECONDS
check "pip install --no-build-isolation -v ." \
  bash -c "cd '$src' && '$tmp/venv/bin/python' -m pip install --no-build-isolation -v . >'$tmp/pip.log' 2>&1 || { tail -30 '$tmp/pip.log'; exit 1; }"
# The time docs/python.md quotes (the CMake build is reused when up to date).
echo "time: pip install . took $((SECONDS - started)) s"
# -v shows the build's progress: setup.py's line and CMake's own (streamed,
# not captured by setup.py).
check "pip install -v shows the CMake build's progress" \
  bash -c "grep -q '^ *qpole: CMake build of the module' '$tmp/pip.log' && grep -q 'Built target _qpole' '$tmp/pip.log'"
[[ $fail -eq 0 ]] && installed_checks "$tmp/venv" pip

# 2. python3 -m build: a wheel (installed into a second venv) and an sdist.
check "python3 -m build --no-isolation --wheel" \
  bash -c "cd '$src' && '$python' -m build --no-isolation --wheel --outdir '$tmp/dist' >'$tmp/build.log'"
wheel="$(ls "$tmp"/dist/qpole-"$version"-cp3*-linux_*.whl 2>/dev/null | head -1 || true)"
if [[ -z "$wheel" ]]; then
  echo "FAIL: no platform wheel qpole-$version-cp3*-linux_*.whl in $tmp/dist: $(ls "$tmp/dist" 2>/dev/null)"
  fail=1
else
  "$python" -m venv --system-site-packages "$tmp/venv-wheel"
  check "pip install the wheel" "$tmp/venv-wheel/bin/python" -m pip install -q "$wheel"
  installed_checks "$tmp/venv-wheel" wheel
fi
check "python3 -m build --no-isolation --sdist" \
  bash -c "cd '$src' && '$python' -m build --no-isolation --sdist --outdir '$tmp/dist' >>'$tmp/build.log'"
sdist="$tmp/dist/qpole-$version.tar.gz"
if [[ -f "$sdist" ]]; then
  listing="$(tar -tzf "$sdist")"
  for f in CMakeLists.txt setup.py pyproject.toml src/cli/main.cc src/core/CMakeLists.txt python/CMakeLists.txt \
           python/qpole/__init__.pyi python/qpole/py.typed configs/tuned/ddqn.toml scripts/ccache.sh \
           tests/CMakeLists.txt bench/CMakeLists.txt fuzz/CMakeLists.txt cmake; do
    grep -q "^qpole-$version/$f" <<<"$listing" || { echo "FAIL: the sdist lacks $f"; fail=1; }
  done
else
  echo "FAIL: no sdist $sdist: $(ls "$tmp/dist" 2>/dev/null)"
  fail=1
fi
if [[ $fail -eq 0 ]]; then echo "install: passed"; else echo "install: failed"; fi
exit $fail
