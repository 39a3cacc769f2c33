"""Joint reaction loads: the wrench each joint's output bearing carries (docs/method.md,
*Loads at the operational point*).

A recursive Newton-Euler pass over the :class:`~isodesign.description.robot.RobotDescription`,
in base-frame axes and batched over configurations. Outward, every joint frame gets its
angular velocity and acceleration and the acceleration of its origin, gravity entering as an
upward acceleration of the base; inward, the force ``f_i`` and moment ``n_i`` (about joint i's
origin) that link i-1 passes to link i through joint i are

.. math::

    f_i = \\sum_{b \\in i} m_b a_b + f_{i+1}, \\qquad
    n_i = \\sum_{b \\in i} (I_b \\dot\\omega_i + \\omega_i \\times I_b \\omega_i + d_b \\times m_b a_b)
          + n_{i+1} + r_{i,i+1} \\times f_{i+1},

over the bodies ``b`` of link i (its inertial; the payload on the last link) with centres
``d_b`` from the origin and centre accelerations ``a_b``. The wrench ``[f; m]`` the operational
point applies to its surroundings enters the last link as ``f`` at the tool point. Expressed in
joint i's frame, the load along the joint axis ``z`` is the *axial force* ``f . z``, the rest of
the force the *radial force*, the moment's part perpendicular to ``z`` the *tilting moment* (about
the joint-frame origin); ``n . z`` is the torque the drive supplies (the joint's force for a
prismatic joint is ``f . z`` instead). The drive's own reflected rotor inertia loads the drive,
not the bearing: it appears only in :attr:`BearingLoads.torque`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.dynamics.layout import payload_inertia
from isodesign.dynamics.terms import ConfigurationBatch
from isodesign.errors import ConfigError

BEARING_COLUMNS = {
    "axial_force": "axial_force [N]",
    "radial_force": "radial_force [N]",
    "tilting_moment": "tilting_moment [N*m]",
}
"""Field name -> table header of the per-joint bearing loads."""


@dataclass(frozen=True, eq=False)
class BearingLoads(ConfigurationBatch):
    """The loads transmitted through every joint at N configurations.

    Attributes:
        q: (N, n) configurations [rad].
        force: (N, n, 3) force on link i from link i-1, joint i's frame axes [N].
        moment: (N, n, 3) its moment about joint i's origin, joint i's frame axes [N*m].
        torque: (N, n) joint torque [N*m] (force [N] if prismatic), reflected rotor inertia
            included: the inverse dynamics ``tau``.
        axes: (n, 3) the joint axes in their own frames.
    """

    q: FloatArray
    force: FloatArray
    moment: FloatArray
    torque: FloatArray
    axes: FloatArray

    @property
    def axial_force(self) -> FloatArray:
        """(N, n) force along the joint axis, signed [N]."""
        return np.einsum("nik,ik->ni", self.force, self.axes)

    @property
    def radial_force(self) -> FloatArray:
        """(N, n) force perpendicular to the joint axis [N]."""
        return _perpendicular(self.force, self.axes)

    @property
    def tilting_moment(self) -> FloatArray:
        """(N, n) moment perpendicular to the joint axis, about the joint-frame origin [N*m]."""
        return _perpendicular(self.moment, self.axes)

    def to_columns(self) -> dict[str, np.ndarray]:
        """Per joint ``j`` the columns ``axial_force_j [N]`` ... (magnitudes of the axial force)."""
        columns: dict[str, np.ndarray] = {}
        values = {
            "axial_force": np.abs(self.axial_force),
            "radial_force": self.radial_force,
            "tilting_moment": self.tilting_moment,
        }
        for j in range(self.dof):
            for name, header in BEARING_COLUMNS.items():
                stem, unit = header.split(" ")
                columns[f"{stem}_{j + 1} {unit}"] = values[name][:, j]
        return columns


@dataclass(frozen=True, eq=False)
class BearingLimits:
    """The largest loads each joint's output bearing is rated for (``inf``: not limited).

    Attributes:
        max_axial_load: (n,) largest axial force [N].
        max_radial_load: (n,) largest radial force [N].
        max_tilting_moment: (n,) largest tilting moment [N*m].

    Raises:
        ConfigError: A limit that is not positive (the key names it).
    """

    max_axial_load: FloatArray
    max_radial_load: FloatArray
    max_tilting_moment: FloatArray

    def __post_init__(self) -> None:
        for name in ("max_axial_load", "max_radial_load", "max_tilting_moment"):
            values = np.asarray(getattr(self, name), dtype=float).reshape(-1)
            if np.any(np.isnan(values)) or np.any(values <= 0.0):
                raise ConfigError(
                    f"bearing limits must be positive, got {values.tolist()}", key=name
                )
            object.__setattr__(self, name, values)

    def utilisation(self, loads: BearingLoads) -> FloatArray:
        """(N, n, 3) each load over its limit (axial, radial, tilting) [-]; above 1 is overloaded.

        Raises:
            ConfigError: Limits for another number of joints.
        """
        limits = np.stack([self.max_axial_load, self.max_radial_load, self.max_tilting_moment], -1)
        if limits.shape != (loads.dof, 3):
            raise ConfigError(
                f"bearing limits for {limits.shape[0]} joints, the arm has {loads.dof}",
                key="max_axial_load",
            )
        values = np.stack(
            [np.abs(loads.axial_force), loads.radial_force, loads.tilting_moment], axis=-1
        )
        return values / limits


def _perpendicular(vectors: FloatArray, axes: FloatArray) -> FloatArray:
    along = np.einsum("nik,ik->ni", vectors, axes)
    rest = vectors - along[:, :, None] * axes[None]
    return np.linalg.norm(rest, axis=2)


def _batch(values: FloatArray | None, count: int, size: int, key: str) -> FloatArray:
    """``values`` as (count, size) (zeros when None), else a ConfigError naming ``key``."""
    if values is None:
        return np.zeros((count, size))
    array = np.asarray(values, dtype=float)
    try:
        array = np.broadcast_to(array, (count, size))
    except ValueError as error:
        raise ConfigError(
            f"{key} of shape {np.shape(values)} does not fit {count} configurations of {size}",
            key=key,
        ) from error
    if not np.all(np.isfinite(array)):
        raise ConfigError(f"{key} must be finite", key=key)
    return array


def _rotation(axis: FloatArray, angle: FloatArray) -> FloatArray:
    """(N, 3, 3) rotations by ``angle`` (N,) about the unit ``axis`` (Rodrigues)."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    s, c = np.sin(angle)[:, None, None], np.cos(angle)[:, None, None]
    return np.eye(3) + s * k + (1.0 - c) * (k @ k)


@dataclass(frozen=True)
class _Body:
    mass: float
    centre: FloatArray  # in the joint frame
    inertia: FloatArray  # about the centre, joint-frame axes


def _bodies(robot: RobotDescription) -> list[list[_Body]]:
    links = [[_Body(j.inertial.mass, j.inertial.com, j.inertial.inertia)] for j in robot.joints]
    if robot.payload is not None:
        links[-1].append(
            _Body(robot.payload.mass, robot.tool_in_joint_frame, payload_inertia(robot))
        )
    return links


def bearing_loads(
    robot: RobotDescription,
    q: FloatArray,
    qd: FloatArray | None = None,
    qdd: FloatArray | None = None,
    wrench: FloatArray | None = None,
) -> BearingLoads:
    """The reaction loads of every joint (statics when ``qd`` and ``qdd`` are omitted).

    Args:
        robot: The arm, its payload (``robot.payload``) included.
        q: (N, n) or (n,) configurations [rad] (m for a prismatic joint).
        qd: Joint velocities [rad/s], same shape (default zero).
        qdd: Joint accelerations [rad/s^2], same shape (default zero).
        wrench: (6,) or (N, 6) ``[f; m]`` the operational point applies to its surroundings,
            base axes [N, N*m] (default none).

    Raises:
        ConfigError: Arrays of the wrong shape or not finite.
    """
    config = np.atleast_2d(np.asarray(q, dtype=float))
    count, n = config.shape
    if n != robot.dof:
        raise ConfigError(f"q needs {robot.dof} joint values, got {n}", key="q")
    config = _batch(config, count, n, "q")
    velocity, acceleration = _batch(qd, count, n, "qd"), _batch(qdd, count, n, "qdd")
    applied = _batch(wrench, count, 6, "wrench")

    rotation, origin = np.broadcast_to(np.eye(3), (count, 3, 3)), np.zeros((count, 3))
    omega, omega_dot = np.zeros((count, 3)), np.zeros((count, 3))
    linear = np.broadcast_to(-robot.gravity, (count, 3)).copy()
    frames: list[tuple[FloatArray, FloatArray]] = []
    link_force, link_moment, axes_world = [], [], []
    for i, (joint, bodies) in enumerate(zip(robot.joints, _bodies(robot), strict=True)):
        placed = rotation @ joint.placement[:3, :3]
        offset = rotation @ joint.placement[:3, 3]
        axis = placed @ joint.axis
        qd_i, qdd_i = velocity[:, i, None], acceleration[:, i, None]
        linear = linear + np.cross(omega_dot, offset) + np.cross(omega, np.cross(omega, offset))
        if joint.is_prismatic:
            offset = offset + axis * config[:, i, None]
            linear = (
                linear
                + np.cross(omega_dot, axis * config[:, i, None])
                + np.cross(omega, np.cross(omega, axis * config[:, i, None]))
                + 2.0 * np.cross(omega, axis * qd_i)
                + axis * qdd_i
            )
            rotation = placed
        else:
            rotation = placed @ _rotation(joint.axis, config[:, i])
            omega_dot = omega_dot + axis * qdd_i + np.cross(omega, axis * qd_i)
            omega = omega + axis * qd_i
        origin = origin + offset
        frames.append((rotation, origin))
        axes_world.append(axis)
        force, moment = _link_wrench(bodies, rotation, linear, omega, omega_dot)
        link_force.append(force)
        link_moment.append(moment)
    return _inward(
        robot, frames, link_force, link_moment, axes_world, applied, config, acceleration
    )


def _link_wrench(
    bodies: list[_Body],
    rotation: FloatArray,
    linear: FloatArray,
    omega: FloatArray,
    omega_dot: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """(N, 3) rate of change of the link's momentum: force, and moment about its joint origin
    (``linear``: the origin's acceleration, gravity included)."""
    force, moment = np.zeros_like(linear), np.zeros_like(linear)
    for body in bodies:
        arm = rotation @ body.centre
        centre_acc = linear + np.cross(omega_dot, arm) + np.cross(omega, np.cross(omega, arm))
        inertia = rotation @ body.inertia @ np.swapaxes(rotation, 1, 2)
        spin = np.einsum("nij,nj->ni", inertia, omega)
        inertial_force = body.mass * centre_acc
        force = force + inertial_force
        moment = moment + (
            np.einsum("nij,nj->ni", inertia, omega_dot)
            + np.cross(omega, spin)
            + np.cross(arm, inertial_force)
        )
    return force, moment


def _inward(
    robot: RobotDescription,
    frames: list[tuple[FloatArray, FloatArray]],
    link_force: list[FloatArray],
    link_moment: list[FloatArray],
    axes_world: list[FloatArray],
    applied: FloatArray,
    config: FloatArray,
    acceleration: FloatArray,
) -> BearingLoads:
    """The inward pass: each joint's force and moment, in its frame, and the joint torques."""
    count, n = config.shape
    last_rotation, last_origin = frames[-1]
    tool = last_origin + last_rotation @ robot.tool_in_joint_frame
    child_force = applied[:, :3]
    child_moment = applied[:, 3:] + np.cross(tool - last_origin, child_force)
    force_local, moment_local = np.empty((count, n, 3)), np.empty((count, n, 3))
    torque = np.empty((count, n))
    child_origin = last_origin
    for i in reversed(range(n)):
        rotation, origin = frames[i]
        force = link_force[i] + child_force
        moment = link_moment[i] + child_moment + np.cross(child_origin - origin, child_force)
        transposed = np.swapaxes(rotation, 1, 2)
        force_local[:, i] = np.einsum("nij,nj->ni", transposed, force)
        moment_local[:, i] = np.einsum("nij,nj->ni", transposed, moment)
        joint = robot.joints[i]
        driven = force if joint.is_prismatic else moment
        torque[:, i] = np.einsum("ni,ni->n", driven, axes_world[i]) + (
            joint.actuator.reflected_inertia * acceleration[:, i]
        )
        child_force, child_moment, child_origin = force, moment, origin
    axes = np.array([j.axis for j in robot.joints])
    return BearingLoads(config, force_local, moment_local, torque, axes)
