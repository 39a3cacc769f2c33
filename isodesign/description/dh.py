"""Denavit-Hartenberg parameters -> joint placements, link frames and inertials.

Frames follow :mod:`isodesign.description.robot`: every joint moves along the z axis of its
joint frame. A revolute joint's variable is the angle, ``theta_i = q_i + offset_i``; a
prismatic joint's is the link offset, ``d_i = d + q_i`` with the constant angle
``theta_i = offset_i``. Since ``T_z`` commutes with ``R_z``, both move the joint frame by
``R_z(q)`` or ``T_z(q)`` after the placements below.

* Modified (Craig) DH: row ``i`` holds ``a_{i-1}, alpha_{i-1}, d_i, offset_i`` and

  .. math:: P_i = R_x(\\alpha_{i-1}) T_x(a_{i-1}) R_z(\\mathrm{offset}_i) T_z(d_i),

  the joint frame is the link frame and the inertial is used as given.
* Standard DH: row ``i`` holds ``a_i, alpha_i, d_i, offset_i``; joint ``i`` turns about
  z of DH frame ``i-1``, so with :math:`L_k = R_z(\\mathrm{offset}_k) T_z(d_k) T_x(a_k) R_x(\\alpha_k)`
  the placements are :math:`P_1 = I`, :math:`P_i = L_{i-1}`, the link frame of joint ``i`` is
  :math:`L_i` and link ``i``'s inertial (given in DH frame ``i``) is re-expressed through it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import Inertial, JointKind
from isodesign.errors import ModelError

Z_AXIS = np.array([0.0, 0.0, 1.0])


def rot_x(angle: float) -> FloatArray:
    """Homogeneous rotation about x by ``angle`` [rad]."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def rot_z(angle: float) -> FloatArray:
    """Homogeneous rotation about z by ``angle`` [rad]."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1.0, 0], [0, 0, 0, 1.0]])


def trans_x(distance: float) -> FloatArray:
    """Homogeneous translation along x by ``distance`` [m]."""
    pose = np.eye(4)
    pose[0, 3] = distance
    return pose


def trans_z(distance: float) -> FloatArray:
    """Homogeneous translation along z by ``distance`` [m]."""
    pose = np.eye(4)
    pose[2, 3] = distance
    return pose


@dataclass(frozen=True, eq=False)
class DHRow:
    """One DH row (meaning per convention, see the module docstring) and its link inertial.

    Args:
        a: Link length [m].
        alpha: Link twist [rad].
        d: Link offset [m].
        offset: Joint angle at ``q = 0`` [rad] (the constant joint angle if prismatic).
        inertial: Link inertial in the DH link frame.
        kind: ``revolute`` (the variable is the angle) or ``prismatic`` (the variable is d).
    """

    a: float
    alpha: float
    d: float
    offset: float
    inertial: Inertial
    kind: JointKind = "revolute"

    def angle_and_offset(self, q: float) -> tuple[float, float]:
        """``(theta, d)`` at joint value ``q`` [rad or m]."""
        if self.kind == "prismatic":
            return self.offset, self.d + q
        return q + self.offset, self.d


@dataclass(frozen=True, eq=False)
class DHJointFrames:
    """The robot-description frames of one DH joint (see :class:`isodesign.description.robot.Joint`)."""

    placement: FloatArray
    axis: FloatArray
    link_frame: FloatArray
    inertial: Inertial


def standard_link_transform(row: DHRow, q: float = 0.0) -> FloatArray:
    """Standard DH ``T_{i-1,i}(q) = R_z(theta) T_z(d) T_x(a) R_x(alpha)``."""
    theta, d = row.angle_and_offset(q)
    return rot_z(theta) @ trans_z(d) @ trans_x(row.a) @ rot_x(row.alpha)


def modified_link_transform(row: DHRow, q: float = 0.0) -> FloatArray:
    """Modified DH ``T_{i-1,i}(q) = R_x(alpha_{i-1}) T_x(a_{i-1}) R_z(theta) T_z(d)``."""
    theta, d = row.angle_and_offset(q)
    return rot_x(row.alpha) @ trans_x(row.a) @ rot_z(theta) @ trans_z(d)


def dh_joint_frames(
    rows: Sequence[DHRow], convention: Literal["standard", "modified"]
) -> list[DHJointFrames]:
    """Placements, axes, link frames and joint-frame inertials of a DH chain, base to tip."""
    if convention == "modified":
        return [
            DHJointFrames(modified_link_transform(row), Z_AXIS, np.eye(4), row.inertial)
            for row in rows
        ]
    if convention != "standard":
        raise ModelError(f"unknown DH convention {convention!r}; use 'standard' or 'modified'")
    frames = []
    previous = np.eye(4)
    for row in rows:
        link = standard_link_transform(row)
        frames.append(DHJointFrames(previous, Z_AXIS, link, row.inertial.transformed(link)))
        previous = link
    return frames
