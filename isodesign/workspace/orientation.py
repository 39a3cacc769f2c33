"""The tool-orientation task of the inverse kinematics: none, a cone or a fixed frame.

Each kind gives, per posture, an angular error ``e_w`` [rad] (a rotation vector in base-frame
axes that turns the tool towards the goal) and a 3x3 projection ``P`` of the angular Jacobian
rows, so that the iteration solves ``P J_w dq = e_w`` beside the position rows:

* none: ``P = 0``, the tool turns freely (a position-only task);
* cone: the goal is the nearest axis inside the cone to the current tool axis, so a tool axis
  already inside has no error; ``P = I - z z^T`` leaves the spin about the tool axis free;
* frame: ``e_w = 1/2 sum_k r_k x r*_k`` over the tool axes, ``P = I`` (spin fixed).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.units import UnitWarning
from isodesign.workspace.spec import OrientationSpec, looks_like_radians


def rpy_matrix(roll: float, pitch: float, yaw: float) -> FloatArray:
    """``Rz(yaw) Ry(pitch) Rx(roll)`` for angles in [rad]."""
    cr, sr, cp, sp, cy, sy = (f(a) for a in (roll, pitch, yaw) for f in (math.cos, math.sin))
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def angle_between(a: FloatArray, b: FloatArray) -> FloatArray:
    """(m,) angles [rad] between rows of unit vectors, accurate near 0 and pi."""
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.sum(a * b, axis=-1))


@dataclass(frozen=True, eq=False)
class OrientationGoal:
    """A resolved orientation task.

    Attributes:
        kind: ``none``, ``cone`` or ``frame``.
        axis: (3,) unit cone axis (base frame); for a frame, its z axis.
        cone: Cone half-angle [rad] (0 for a frame).
        rotation: (3, 3) the fixed tool frame (identity unless ``kind`` is ``frame``).
    """

    kind: Literal["none", "cone", "frame"]
    axis: FloatArray
    cone: float = 0.0
    rotation: FloatArray = field(default_factory=lambda: np.eye(3))

    def describe(self) -> str:
        if self.kind == "none":
            return "position only (tool orientation free)"
        if self.kind == "cone":
            return (
                f"tool z axis within {math.degrees(self.cone):g} deg of "
                f"{np.round(self.axis, 6).tolist()} (spin about it free)"
            )
        return "fixed tool frame"

    def error(self, rotation: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Angular error (m, 3) [rad] and row projection (m, 3, 3) at tool frames ``rotation``."""
        m = rotation.shape[0]
        if self.kind == "none":
            return np.zeros((m, 3)), np.zeros((m, 3, 3))
        if self.kind == "frame":
            error = 0.5 * np.cross(rotation, self.rotation[None], axis=1).sum(axis=2)
            return error, np.broadcast_to(np.eye(3), (m, 3, 3))
        z = rotation[:, :, 2]
        goal = self.nearest_inside(z)
        projection = np.eye(3) - z[:, :, None] * z[:, None, :]
        return np.cross(z, goal), projection

    def nearest_inside(self, z: FloatArray) -> FloatArray:
        """(m, 3) the unit axes inside the cone nearest to the unit axes ``z``."""
        along = z @ self.axis
        side = z - along[:, None] * self.axis
        norm = np.linalg.norm(side, axis=1)
        # the axis opposite the cone's has every rim axis nearest: take any one
        fallback = np.cross(self.axis, np.eye(3)[int(np.argmin(np.abs(self.axis)))])
        side = np.where(norm[:, None] > 1e-12, side, fallback)
        side /= np.linalg.norm(side, axis=1, keepdims=True)
        rim = math.cos(self.cone) * self.axis + math.sin(self.cone) * side
        inside = angle_between(z, np.broadcast_to(self.axis, z.shape)) <= self.cone
        return np.where(inside[:, None], z, rim)

    def violation(self, rotation: FloatArray) -> FloatArray:
        """(m,) how far [rad] each tool frame is from meeting the goal (0 when met)."""
        m = rotation.shape[0]
        if self.kind == "none":
            return np.zeros(m)
        if self.kind == "frame":
            relative = np.einsum("ji,mjk->mik", self.rotation, rotation)
            vector = np.stack(
                [
                    relative[:, 2, 1] - relative[:, 1, 2],
                    relative[:, 0, 2] - relative[:, 2, 0],
                    relative[:, 1, 0] - relative[:, 0, 1],
                ],
                axis=1,
            )
            trace = np.trace(relative, axis1=1, axis2=2)
            return np.arctan2(np.linalg.norm(vector, axis=1), trace - 1.0)
        z = rotation[:, :, 2]
        excess = angle_between(z, np.broadcast_to(self.axis, z.shape)) - self.cone
        return np.maximum(excess, 0.0)


def orientation_goal(
    spec: OrientationSpec | None, *, file: str | Path | None = None, key: str = "orientation"
) -> OrientationGoal:
    """The goal of a validated orientation block, warning where degrees look like radians."""
    if spec is None:
        return OrientationGoal("none", np.array([0.0, 0.0, 1.0]))
    if spec.axis is not None:
        cone = 0.0 if spec.cone is None else spec.cone
        if looks_like_radians([cone]) and cone > 0:
            _warn(file, f"{key}.cone", f"{cone:g} deg", f"{math.degrees(cone):.4g}")
        axis = np.array(spec.axis, dtype=float)
        return OrientationGoal("cone", axis / np.linalg.norm(axis), math.radians(cone))
    if spec.rpy is not None:
        if looks_like_radians(spec.rpy):
            meant = "[" + ", ".join(f"{math.degrees(v):.4g}" for v in spec.rpy) + "]"
            _warn(file, f"{key}.rpy", f"{spec.rpy} deg", meant)
        rotation = rpy_matrix(*np.radians(spec.rpy))
    else:
        u, _, vt = np.linalg.svd(np.array(spec.matrix, dtype=float))
        rotation = u @ vt  # the nearest rotation: the matrix was checked to a tolerance
    return OrientationGoal("frame", rotation[:, 2].copy(), 0.0, rotation)


def _warn(file: str | Path | None, key: str, written: str, meant: str) -> None:
    where = f"{file}: {key}" if file is not None else key
    warnings.warn(
        f"{where}: {written} looks like radians (orientation angles are in degrees); "
        f"write {meant} if radians were meant",
        UnitWarning,
        stacklevel=3,
    )
