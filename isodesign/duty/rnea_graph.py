"""The CasADi graph of a robot's inverse dynamics, ``tau = A(q) qdd + b(q, qd) + g(q)``.

A recursive Newton-Euler pass in each joint's own frame (Plücker motions ``(w, v)``, ``v`` the
velocity of the frame's origin), on the model of the analysis
(:mod:`isodesign.dynamics.symbolic`): link i with its mass, centre of mass and inertia about it,
an extra point mass on link i at joint i+1's origin (at the tool point on the last link), the
payload at the tool point with the robot's payload inertia, and the reflected rotor inertia
``G_i^2 J_{m,i}`` on the diagonal; the masses, rotor inertias and gear ratios are the design
parameters ``p`` (:class:`~isodesign.dynamics.parameters.DesignParameters`). With ``X_i`` the
motion transform from link i-1 to link i and ``s_i`` joint i's axis in its frame:

.. math::

    v_i = X_i v_{i-1} + s_i \\dot q_i,\\quad
    a_i = X_i a_{i-1} + s_i \\ddot q_i + (v_i \\times s_i) \\dot q_i,\\quad a_0 = (0, -g),

    F_i = I_i a_i + v_i \\times^* I_i v_i + X_{i+1}^* F_{i+1},\\quad
    \\tau_i = s_i \\cdot F_i + G_i^2 J_{m,i} \\ddot q_i.

Local frames keep the body inertias constant, so one pass costs a few hundred operations for
six joints, against the O(n^3) of ``A qdd + qd^T Gamma qd + g``. Placement entries below
:data:`STRUCTURAL_ZERO` (the rounding of ``cos(pi/2)`` in a DH table) are taken as exact zeros so
they cost no instructions; this changes no torque by more than about 1e-16 relative.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.dynamics.layout import payload_inertia
from isodesign.dynamics.parameters import DesignParameters
from isodesign.dynamics.spatial import RigidInertia, axis_rotation, constant, motion_cross

STRUCTURAL_ZERO = 1e-15
"""Placement entries (rotation [-], translation [m]) of smaller magnitude are exact zeros."""

Motion = tuple[ca.SX, ca.SX]


def _snapped(values: FloatArray) -> ca.SX:
    array = np.array(values, dtype=float)
    array[np.abs(array) < STRUCTURAL_ZERO] = 0.0
    return constant(array)


def _force_cross(motion: Motion, force: Motion) -> Motion:
    """The spatial cross product ``v x* f`` of a motion ``(w, v)`` and a force ``(n, f)``."""
    return (
        ca.cross(motion[0], force[0]) + ca.cross(motion[1], force[1]),
        ca.cross(motion[0], force[1]),
    )


def _link_inertias(robot: RobotDescription, p: ca.SX) -> list[RigidInertia]:
    """Each link's inertia about its joint frame's origin, in that frame."""
    n = robot.dof
    layout = DesignParameters(n)
    link_mass, carried = p[layout.link_mass], p[layout.carried_mass]
    tool = robot.tool_in_joint_frame
    eye = ca.SX.eye(3)
    bodies = []
    for i, joint in enumerate(robot.joints):
        inertial = joint.inertial
        body = RigidInertia.from_body(
            link_mass[i], constant(inertial.com), constant(inertial.inertia), eye
        )
        carried_at = robot.joints[i + 1].placement[:3, 3] if i + 1 < n else tool
        body = body + RigidInertia.from_body(carried[i], _snapped(carried_at), ca.SX(3, 3), eye)
        if i == n - 1:
            payload = RigidInertia.from_body(
                p[layout.payload_mass], _snapped(tool), constant(payload_inertia(robot)), eye
            )
            body = body + payload
        bodies.append(body)
    return bodies


def inverse_dynamics_function(robot: RobotDescription) -> ca.Function:
    """``inverse_dynamics(q, qd, qdd, p) -> tau`` (n) [N*m] of ``robot`` (see the module docstring)."""
    n = robot.dof
    layout = DesignParameters(n)
    q, qd, qdd = (ca.SX.sym(name, n) for name in ("q", "qd", "qdd"))
    p = ca.SX.sym("p", layout.size)
    rotor, gear = p[layout.rotor_inertia], p[layout.gear_ratio]
    zero = ca.SX.zeros(3)
    velocity: Motion = (zero, zero)
    acceleration: Motion = (zero, -constant(robot.gravity))
    transforms: list[tuple[ca.SX, ca.SX]] = []
    axes: list[Motion] = []
    forces: list[Motion] = []
    for i, (joint, body) in enumerate(zip(robot.joints, _link_inertias(robot, p), strict=True)):
        rotation, origin = _snapped(joint.placement[:3, :3]), _snapped(joint.placement[:3, 3])
        axis = constant(joint.axis)
        if joint.is_prismatic:
            origin = origin + ca.mtimes(rotation, axis) * q[i]
            motion: Motion = (zero, axis)
        else:
            rotation = ca.mtimes(rotation, axis_rotation(joint.axis, q[i]))
            motion = (axis, zero)
        transforms.append((rotation, origin))
        axes.append(motion)
        inverse = rotation.T
        velocity = (
            ca.mtimes(inverse, velocity[0]) + motion[0] * qd[i],
            ca.mtimes(inverse, velocity[1] + ca.cross(velocity[0], origin)) + motion[1] * qd[i],
        )
        bias = motion_cross(velocity, motion)
        acceleration = (
            ca.mtimes(inverse, acceleration[0]) + motion[0] * qdd[i] + bias[0] * qd[i],
            ca.mtimes(inverse, acceleration[1] + ca.cross(acceleration[0], origin))
            + motion[1] * qdd[i]
            + bias[1] * qd[i],
        )
        inertial = body.apply(*acceleration)
        gyroscopic = _force_cross(velocity, body.apply(*velocity))
        forces.append((inertial[0] + gyroscopic[0], inertial[1] + gyroscopic[1]))
    tau = ca.SX(n, 1)
    for i in reversed(range(n)):
        moment, force = forces[i]
        tau[i] = ca.dot(axes[i][0], moment) + ca.dot(axes[i][1], force)
        tau[i] += gear[i] ** 2 * rotor[i] * qdd[i]
        if i:
            rotation, origin = transforms[i]
            parent_force = ca.mtimes(rotation, force)
            parent_moment = ca.mtimes(rotation, moment) + ca.cross(origin, parent_force)
            previous = forces[i - 1]
            forces[i - 1] = (previous[0] + parent_moment, previous[1] + parent_force)
    return ca.Function(
        "inverse_dynamics", [q, qd, qdd, p], [tau], ["q", "qd", "qdd", "p"], ["tau"], {"cse": True}
    )
