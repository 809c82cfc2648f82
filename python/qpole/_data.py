"""Where the package keeps its data: the configs/ tree of the source (run
configs, tuned presets, studies, the report's figures and claims)."""

from __future__ import annotations

from pathlib import Path

_PACKAGE_DIR = Path(__file__).resolve().parent


def configs_dir() -> Path:
    """The ``configs/`` directory that came with this package: a copy of the
    source tree's ``configs/`` in an installed package (``pip install .``,
    ``cmake --install``), a link to it in the build tree. Config files are
    then ``qpole.configs_dir() / "tuned" / "ddqn.toml"``, studies
    ``qpole.configs_dir() / "studies"``. Raises ``FileNotFoundError`` when the
    package was assembled without it."""
    path = _PACKAGE_DIR / "configs"
    if not path.is_dir():
        raise FileNotFoundError(
            f"{path} does not exist: this qpole package was assembled without its configs/ "
            "(build it with scripts/build.sh, or install it with `pip install .` or cmake --install)"
        )
    return path
