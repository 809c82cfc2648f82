"""The ``qpole`` command of an installed package (``pip install .``): runs the
C++ CLI that the package carries as ``qpole/qpole-cli``."""

from __future__ import annotations

import os
import sys
from pathlib import Path

CLI_BINARY = Path(__file__).resolve().parent / "qpole-cli"


def main() -> None:
    """Replaces this process with the C++ ``qpole`` binary, passing the
    command-line arguments on; exits with status 1 and says why when the
    package carries no binary (the build tree, ``cmake --install``: run the
    build's ``src/cli/qpole`` there)."""
    if not os.access(CLI_BINARY, os.X_OK):
        sys.stderr.write(
            f"qpole: {CLI_BINARY} is missing or not executable: this qpole package carries no CLI "
            "(only `pip install .` bundles it; in a build tree run <build>/src/cli/qpole)\n"
        )
        sys.exit(1)
    os.execv(CLI_BINARY, ["qpole", *sys.argv[1:]])
