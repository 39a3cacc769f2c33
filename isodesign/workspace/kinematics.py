"""Forward kinematics and the geometric Jacobian of a serial arm, vectorised over postures.

The inverse kinematics iterates thousands of postures at once; NumPy over the batch makes one
iteration a few array operations. The frames follow :mod:`isodesign.description.robot`: joint
``i``'s frame is joint ``i-1``'s times ``placement`` times the joint motion; the *tool frame*
is the last link frame moved to the operational point.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from isodesign.arrays import BoolArray, FloatArray
from isodesign.description.robot import RobotDescription


@dataclass(frozen=True)
class ToolPoses:
    """Tool poses of m postures.

    Attributes:
        position: (m, 3) operational point [m] in the base frame.
        rotation: (m, 3, 3) tool frame axes (columns) in the base frame.
        jacobian: (m, 6, n) rows ``[v; w]`` of the tool point in base-frame axes, or None.
    """

    position: FloatArray
    rotation: FloatArray
    jacobian: FloatArray | None = None

    @property
    def tool_axis(self) -> FloatArray:
        """(m, 3) the tool frame's z axis in the base frame."""
        return self.rotation[:, :, 2]


def _skew(v: FloatArray) -> FloatArray:
    out = np.zeros((*v.shape[:-1], 3, 3))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


@dataclass(frozen=True, eq=False)
class ChainKinematics:
    """The kinematic constants of a robot, evaluated for batches of postures.

    Attributes:
        placements: (n, 4, 4) joint frame in the previous one at q = 0.
        axes: (n, 3) unit joint axes in their joint frames.
        prismatic: (n,) True for sliding joints.
        tool_point: (3,) operational point [m] in the last joint frame.
        tool_rotation: (3, 3) last link frame in the last joint frame.
    """

    placements: FloatArray
    axes: FloatArray
    prismatic: BoolArray
    tool_point: FloatArray
    tool_rotation: FloatArray

    @staticmethod
    def of(robot: RobotDescription) -> ChainKinematics:
        return ChainKinematics(
            np.array([j.placement for j in robot.joints]),
            np.array([j.axis for j in robot.joints]),
            robot.prismatic,
            np.array(robot.tool_in_joint_frame),
            np.array(robot.joints[-1].link_frame[:3, :3]),
        )

    @property
    def dof(self) -> int:
        return self.axes.shape[0]

    def poses(self, q: FloatArray, *, jacobian: bool = False) -> ToolPoses:
        """Tool poses at the (m, n) postures ``q`` [rad, m], with the Jacobian if asked."""
        q = np.atleast_2d(np.asarray(q, dtype=float))
        m = q.shape[0]
        rotation = np.broadcast_to(np.eye(3), (m, 3, 3))
        origin = np.zeros((m, 3))
        origins, axes = [], []
        for i in range(self.dof):
            placement = self.placements[i]
            origin = origin + rotation @ placement[:3, 3]
            axis = rotation @ (placement[:3, :3] @ self.axes[i])
            origins.append(origin)
            axes.append(axis)
            if self.prismatic[i]:
                rotation = rotation @ placement[:3, :3]
                origin = origin + axis * q[:, i : i + 1]
            else:
                # placement times Rodrigues' turn, I + sin K + (1 - cos) K^2, in one product
                k = _skew(self.axes[i])
                fixed, once, twice = (
                    placement[:3, :3],
                    placement[:3, :3] @ k,
                    placement[:3, :3] @ k @ k,
                )
                sine = np.sin(q[:, i])[:, None, None]
                versine = (1.0 - np.cos(q[:, i]))[:, None, None]
                rotation = rotation @ (fixed + sine * once + versine * twice)
        position = origin + rotation @ self.tool_point
        tool_rotation = rotation @ self.tool_rotation
        if not jacobian:
            return ToolPoses(position, tool_rotation)
        z = np.stack(axes, axis=2)  # (m, 3, n)
        lever = position[:, :, None] - np.stack(origins, axis=2)
        linear = np.where(self.prismatic, z, np.cross(z, lever, axis=1))
        angular = np.where(self.prismatic, 0.0, z)
        return ToolPoses(position, tool_rotation, np.concatenate([linear, angular], axis=1))
