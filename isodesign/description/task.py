"""The task: which components of the operational twist the analysis is about.

The operational twist is ``[vx, vy, vz, wx, wy, wz]`` at the operational point, base-frame
axes, the row order of the Jacobian. A task selects some of them: all six for a spatial arm,
``vx, vy, vz`` for pick-and-place, ``vx, vy, vz, wz`` for a SCARA. Linear components make the
subspace in which ``a_iso`` is a ball, angular ones the subspace of ``b_iso``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from isodesign.errors import ConfigError

TWIST_COMPONENTS = ("vx", "vy", "vz", "wx", "wy", "wz")
"""Names of the operational twist's components, in Jacobian row order."""

SUGGESTED_TASKS = {
    1: "vx (one direction)",
    2: "vx,vy (planar position)",
    3: "vx,vy,wz (planar) or vx,vy,vz (position)",
    4: "vx,vy,vz,wz (a SCARA)",
    5: "vx,vy,vz,wx,wy",
}
"""What to suggest to an arm with fewer than six joints that names no task."""


@dataclass(frozen=True)
class Task:
    """A selection of twist components, kept in Jacobian row order.

    Args:
        components: Distinct names from :data:`TWIST_COMPONENTS`.
    """

    components: tuple[str, ...] = TWIST_COMPONENTS

    def __post_init__(self) -> None:
        ordered = tuple(name for name in TWIST_COMPONENTS if name in self.components)
        object.__setattr__(self, "components", ordered)

    @property
    def rows(self) -> tuple[int, ...]:
        """Indices of the selected rows of the 6 x n Jacobian."""
        return tuple(TWIST_COMPONENTS.index(name) for name in self.components)

    @property
    def linear_rows(self) -> tuple[int, ...]:
        """Positions, within :attr:`rows`, of the linear components."""
        return tuple(k for k, name in enumerate(self.components) if name.startswith("v"))

    @property
    def angular_rows(self) -> tuple[int, ...]:
        """Positions, within :attr:`rows`, of the angular components."""
        return tuple(k for k, name in enumerate(self.components) if name.startswith("w"))

    @property
    def dimension(self) -> int:
        return len(self.components)

    @property
    def is_full(self) -> bool:
        return self.components == TWIST_COMPONENTS

    def __str__(self) -> str:
        return ",".join(self.components)


def parse_task(value: object, *, file: str | None = None, key: str = "task") -> Task:
    """A task from ``"vx,vy,vz"`` or ``["vx", "vy", "vz"]``.

    Raises:
        ConfigError: Unknown or repeated components, or an empty task, naming ``file``/``key``.
    """
    if isinstance(value, str):
        names = [part.strip() for part in value.split(",") if part.strip()]
    elif isinstance(value, Sequence) and all(isinstance(part, str) for part in value):
        names = [part.strip() for part in value]
    else:
        raise ConfigError(
            f"must be a list of twist components from {', '.join(TWIST_COMPONENTS)}, got {value!r}",
            file=file,
            key=key,
        )
    unknown = [name for name in names if name not in TWIST_COMPONENTS]
    if unknown:
        raise ConfigError(
            f"unknown component(s) {', '.join(unknown)}; choose from {', '.join(TWIST_COMPONENTS)}",
            file=file,
            key=key,
        )
    if len(set(names)) != len(names):
        raise ConfigError(f"repeated component in {names}", file=file, key=key)
    if not names:
        raise ConfigError("must name at least one twist component", file=file, key=key)
    return Task(tuple(names))


def default_task(joint_count: int, *, file: str | None = None, key: str = "task") -> Task:
    """All six components for an arm of six or more joints.

    Raises:
        ConfigError: The arm has fewer than six joints, so it must name its task.
    """
    if joint_count >= len(TWIST_COMPONENTS):
        return Task()
    suggestion = SUGGESTED_TASKS.get(joint_count, "vx,vy,wz")
    raise ConfigError(
        f"an arm of {joint_count} joints cannot move in all six directions: name the task, "
        f"for example `task: [{suggestion.split(' ')[0]}]` ({suggestion})",
        file=file,
        key=key,
    )
