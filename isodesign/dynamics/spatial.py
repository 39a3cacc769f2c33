"""CasADi SX spatial-vector algebra for serial arms, everything in the base frame.

Motion vectors are Plücker pairs ``(w, v)`` (angular velocity, velocity of the body point at
the base origin); rigid-body inertias are kept as ``(ibar, h, m)``: the rotational inertia
about the base origin, the first moment ``m c`` and the mass, so that composite inertias are
plain sums and the spatial inertia is

.. math::

    I = \\begin{bmatrix} \\bar I & [h]_\\times \\\\ -[h]_\\times & m 1 \\end{bmatrix}.

Numeric (NumPy) constants are entered entry by entry so that structural zeros of the robot
(axes along z, zero offsets) stay zeros in the SX graph and cost no instructions.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from isodesign.arrays import FloatArray


def skew(v: ca.SX) -> ca.SX:
    """The 3x3 cross-product matrix ``[v]x`` with ``[v]x u = v x u``."""
    return ca.vertcat(
        ca.horzcat(0, -v[2], v[1]),
        ca.horzcat(v[2], 0, -v[0]),
        ca.horzcat(-v[1], v[0], 0),
    )


def constant(matrix: FloatArray) -> ca.SX:
    """A NumPy array as an SX constant with its exact zeros kept structural."""
    array = np.atleast_2d(np.asarray(matrix, dtype=float))
    if np.ndim(matrix) == 1:
        array = array.T
    out = ca.SX(array.shape[0], array.shape[1])
    for (i, j), value in np.ndenumerate(array):
        if value != 0.0:
            out[i, j] = value
    return out


def axis_rotation(axis: FloatArray, angle: ca.SX) -> ca.SX:
    """Rotation by ``angle`` [rad] about the unit ``axis`` (Rodrigues' formula).

    .. math:: R = 1 + \\sin\\theta [a]_\\times + (1 - \\cos\\theta) [a]_\\times^2
    """
    a = np.asarray(axis, dtype=float)
    k = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    k2 = k @ k
    s, c = ca.sin(angle), ca.cos(angle)
    versine = 1 - c
    out = ca.SX(3, 3)
    for i in range(3):
        for j in range(3):
            entry = ca.SX(1.0 if i == j else 0.0)
            if k[i, j] != 0.0:
                entry = entry + k[i, j] * s
            if k2[i, j] != 0.0:
                entry = entry + k2[i, j] * versine
            out[i, j] = entry
    return out


@dataclass(frozen=True)
class Frame:
    """A pose in the base frame: ``rotation`` (3x3 SX) and ``origin`` (3 SX) [m]."""

    rotation: ca.SX
    origin: ca.SX

    def point(self, local: FloatArray) -> ca.SX:
        """A point fixed in this frame [m], expressed in the base frame."""
        return self.origin + ca.mtimes(self.rotation, constant(local))

    def direction(self, local: FloatArray) -> ca.SX:
        """A direction fixed in this frame, expressed in the base frame."""
        return ca.mtimes(self.rotation, constant(local))

    def child(self, placement: FloatArray, rotation: ca.SX | None = None) -> Frame:
        """The frame at ``placement`` (4x4, this frame), then rotated by ``rotation`` (local)."""
        r = ca.mtimes(self.rotation, constant(placement[:3, :3]))
        if rotation is not None:
            r = ca.mtimes(r, rotation)
        return Frame(r, self.point(placement[:3, 3]))

    def slid(self, axis: FloatArray, distance: ca.SX) -> Frame:
        """This frame translated by ``distance`` [m] along its own unit ``axis``."""
        return Frame(self.rotation, self.origin + self.direction(axis) * distance)


@dataclass(frozen=True)
class RigidInertia:
    """A rigid-body inertia about the base origin, base axes (see the module docstring).

    Attributes:
        ibar: 3x3 rotational inertia about the base origin [kg*m^2].
        first_moment: ``m c`` [kg*m], ``c`` the centre of mass in the base frame.
        mass: [kg].
    """

    ibar: ca.SX
    first_moment: ca.SX
    mass: ca.SX

    @staticmethod
    def from_body(
        mass: ca.SX, com: ca.SX, inertia_about_com: ca.SX, rotation: ca.SX
    ) -> RigidInertia:
        """A body of ``mass`` [kg] at ``com`` (base frame) with a local inertia about its COM.

        Args:
            mass: Mass [kg] (SX, possibly a design parameter).
            com: Centre of mass in the base frame [m].
            inertia_about_com: 3x3 inertia about the COM in the body frame [kg*m^2].
            rotation: Orientation of the body frame in the base frame.
        """
        sc = skew(com)
        rotated = ca.mtimes([rotation, inertia_about_com, rotation.T])
        return RigidInertia(rotated - mass * ca.mtimes(sc, sc), mass * com, mass)

    def __add__(self, other: RigidInertia) -> RigidInertia:
        return RigidInertia(
            self.ibar + other.ibar, self.first_moment + other.first_moment, self.mass + other.mass
        )

    def apply(self, angular: ca.SX, linear: ca.SX) -> tuple[ca.SX, ca.SX]:
        """The spatial momentum ``(n, f)`` of the motion ``(angular, linear)``."""
        h = self.first_moment
        return (
            ca.mtimes(self.ibar, angular) + ca.cross(h, linear),
            self.mass * linear - ca.cross(h, angular),
        )


def joint_motion(axis: ca.SX, origin: ca.SX, *, prismatic: bool = False) -> tuple[ca.SX, ca.SX]:
    """The Plücker motion axis of a joint: ``(z, o x z)`` revolute through ``origin``, ``(0, z)``
    prismatic along ``z``."""
    if prismatic:
        return ca.SX.zeros(3), axis
    return axis, ca.cross(origin, axis)


def motion_cross(a: tuple[ca.SX, ca.SX], b: tuple[ca.SX, ca.SX]) -> tuple[ca.SX, ca.SX]:
    """The spatial motion cross product ``a x b`` of Plücker motions ``(w, v)``."""
    return ca.cross(a[0], b[0]), ca.cross(a[0], b[1]) + ca.cross(a[1], b[0])


def motion_dot(a: tuple[ca.SX, ca.SX], b: tuple[ca.SX, ca.SX]) -> ca.SX:
    """The pairing ``a . b`` of a motion and a force (or momentum), both ``(angular, linear)``."""
    return ca.dot(a[0], b[0]) + ca.dot(a[1], b[1])
