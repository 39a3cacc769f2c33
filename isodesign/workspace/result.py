"""The configurations a workspace resolves to, with their targets and the unreachable ones."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from isodesign.arrays import FloatArray, IntArray

TARGET_COLUMNS = ("x [m]", "y [m]", "z [m]", "tool_x [-]", "tool_y [-]", "tool_z [-]")
"""Per-configuration columns of a workspace: the target point and the achieved tool z axis."""


@dataclass(frozen=True, eq=False)
class WorkspaceSolutions:
    """Joint configurations reaching the targets of a workspace.

    Attributes:
        q: (N, n) joint configurations [rad, m], ordered by target, then by seed.
        target_index: (N,) the target each row reaches (0-based into ``targets``).
        targets: (T, 3) every target position [m] in the base frame.
        tool_axis: (N, 3) each row's tool z axis (unit, base frame).
        unreachable: (U,) targets no seed reached, ascending.
        method: One line saying how the configurations were found (for the report).
    """

    q: FloatArray
    target_index: IntArray
    targets: FloatArray
    tool_axis: FloatArray
    unreachable: IntArray
    method: str

    def __post_init__(self) -> None:
        for name in ("q", "target_index", "targets", "tool_axis", "unreachable"):
            getattr(self, name).setflags(write=False)

    @property
    def count(self) -> int:
        """Number of configurations N."""
        return int(self.q.shape[0])

    @property
    def position(self) -> FloatArray:
        """(N, 3) the target position [m] of each row."""
        return self.targets[self.target_index]

    @property
    def unreachable_positions(self) -> FloatArray:
        """(U, 3) positions [m] of the targets no seed reached."""
        return self.targets[self.unreachable]

    @property
    def reached(self) -> int:
        """Number of targets with at least one configuration."""
        return int(self.targets.shape[0] - self.unreachable.size)

    def target_columns(self) -> dict[str, FloatArray]:
        """The :data:`TARGET_COLUMNS` of every row, for a table beside the joint angles."""
        values = np.column_stack([self.position, self.tool_axis])
        return {name: values[:, k] for k, name in enumerate(TARGET_COLUMNS)}
