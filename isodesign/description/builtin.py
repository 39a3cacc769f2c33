"""The robot files shipped with isodesign (``configs/robots/`` of the repository)."""

from __future__ import annotations

from pathlib import Path

from isodesign.shipped import shipped_folder


def builtin_robot_dir() -> Path:
    """The folder of the built-in robot files (``configs/robots``, shipped in the wheel)."""
    return shipped_folder("robots")


def builtin_robot_names() -> list[str]:
    """Names of the built-in robots (file stems of ``configs/robots/*.yaml``), sorted."""
    directory = builtin_robot_dir()
    if not directory.is_dir():
        return []
    return sorted(path.stem for path in directory.glob("*.yaml"))


def builtin_robot_path(name: str) -> Path | None:
    """The file of built-in robot ``name``, or None if there is none."""
    path = builtin_robot_dir() / f"{name}.yaml"
    return path if name in builtin_robot_names() else None


def is_builtin_file(path: Path) -> bool:
    """Whether ``path`` is one of the built-in robot files."""
    return path.resolve().parent == builtin_robot_dir().resolve()
