"""The build step of `pip install .` and `python3 -m build` (pyproject.toml
holds the metadata): builds the Python module and the CLI with the project's
own CMake build, then puts them and configs/ into the package.

The CMake build directory is $QPOLE_BUILD_DIR, else build/ beside this file,
the one scripts/build.sh uses: an existing build is reused as configured (only
the module, the CLI and the Python package are brought up to date), a missing
one is configured as scripts/build.sh does (Release, through ccache when
installed). The module must have been built for the Python that installs it.
"""

from __future__ import annotations

import glob
import os
import re
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

from setuptools import Distribution, setup
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent


def project_version() -> str:
    text = (ROOT / "CMakeLists.txt").read_text()
    m = re.search(r"project\(qpole\s+VERSION\s+([0-9.]+)", text)
    if not m:
        raise RuntimeError(f"{ROOT / 'CMakeLists.txt'}: no `project(qpole VERSION x.y.z ...)` line")
    return m.group(1)


def cmake_build_dir() -> Path:
    return Path(os.environ.get("QPOLE_BUILD_DIR") or ROOT / "build").resolve()


def cached_source_dir(build: Path) -> Path | None:
    """The source tree a configured build directory belongs to (None if unconfigured)."""
    cache = build / "CMakeCache.txt"
    if not cache.is_file():
        return None
    m = re.search(r"^CMAKE_HOME_DIRECTORY:INTERNAL=(.*)$", cache.read_text(), re.M)
    return Path(m.group(1)).resolve() if m else None


class CMakeBuildPy(build_py):
    """build_py, then the CMake targets _qpole, qpole and qpole_python, whose
    outputs are copied into the built package with configs/."""

    def run(self) -> None:
        super().run()
        build = cmake_build_dir()
        source = cached_source_dir(build)
        if source is not None and source != ROOT:
            raise RuntimeError(
                f"CMake build directory {build} belongs to the source tree {source}, not {ROOT}; "
                "set QPOLE_BUILD_DIR to a build directory of this tree (or to a new one)"
            )
        # scripts/ccache.sh gives the compiler launcher and ccache's settings.
        script = 'source "$1/scripts/ccache.sh"\n'
        if source is None:
            script += 'cmake -S "$1" -B "$2" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" -DPython3_EXECUTABLE="$3"\n'
        script += 'cmake --build "$2" -j"$(nproc)" --target _qpole qpole qpole_python\n'
        python = os.path.realpath(sys.executable)  # the interpreter behind a venv's python
        # CMake's output is not captured: it streams to pip, which shows it
        # line by line with `pip install -v .` (without -v only its spinner).
        print(f"qpole: CMake build of the module and the CLI in {build} "
              f"({'reusing it' if source else 'a new build: minutes on 2 cores'})", flush=True)
        subprocess.run(["bash", "-c", script, "build", str(ROOT), str(build), python], check=True)

        package = Path(self.build_lib) / "qpole"
        module = build / "python" / "qpole" / ("_qpole" + sysconfig.get_config_var("EXT_SUFFIX"))
        if not module.is_file():
            found = sorted(glob.glob(str(build / "python" / "qpole" / "_qpole*")))
            raise RuntimeError(
                f"{module} was not built: the CMake build in {build} is for another Python "
                f"(it holds {found or 'no module'}), this is {sys.executable} "
                f"({sys.version.split()[0]}); set QPOLE_BUILD_DIR to a new directory"
            )
        shutil.copy2(module, package / module.name)
        shutil.copy2(build / "src" / "cli" / "qpole", package / "qpole-cli")
        shutil.rmtree(package / "configs", ignore_errors=True)
        shutil.copytree(ROOT / "configs", package / "configs")


class BinaryDistribution(Distribution):
    """The wheel holds a compiled module: tag it for this Python and platform."""

    def has_ext_modules(self) -> bool:
        return True


setup(
    version=project_version(),
    # setuptools' own build files beside the CMake build, not in the source tree.
    options={"build": {"build_base": str(cmake_build_dir() / "setuptools")}},
    cmdclass={"build_py": CMakeBuildPy},
    distclass=BinaryDistribution,
)
