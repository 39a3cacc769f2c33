"""The data folders shipped with isodesign: the repository's ``configs/<folder>/``.

The repository keeps its data at the top level (``configs/robots/``, ``configs/catalogues/``,
...). A wheel carries the same tree, every file of every folder, as the package
``isodesign.configs`` (``setup.py`` maps ``configs/`` onto it), found with
:mod:`importlib.resources`. When isodesign is imported from a source checkout (an editable
install, or a working tree on ``sys.path``) the checkout's own ``configs/`` is used: setuptools'
editable finder does not map a nested package folder, and a working tree must see its own files
even where another checkout is installed.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

DATA_PACKAGE = "isodesign.configs"
"""The package that carries ``configs/`` in an installed wheel."""


def _checkout_configs() -> Path | None:
    root = Path(__file__).resolve().parents[1]
    configs = root / "configs"
    return configs if (root / "pyproject.toml").is_file() and configs.is_dir() else None


def shipped_folder(folder: str) -> Path:
    """The shipped data folder ``configs/<folder>`` (it may not exist: check ``is_dir()``)."""
    checkout = _checkout_configs()
    if checkout is not None:
        return checkout / folder
    try:
        base = resources.files(DATA_PACKAGE)
    except ModuleNotFoundError:
        return Path(__file__).resolve().parent / "configs" / folder
    # an installed wheel is unpacked on disk, so the resource is a real folder
    return Path(str(base / folder))
