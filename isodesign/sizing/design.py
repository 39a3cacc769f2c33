"""Apply a sized design to a robot description: bounds, gear ratios, rotors, carried motor masses."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import Inertial, RobotDescription
from isodesign.errors import ModelError

NEGLIGIBLE_MASS = 1e-9
"""Carried masses below this [kg] (solver round-off around zero) are not added."""


def baseline_bounds(robot: RobotDescription) -> FloatArray:
    """The symmetric bounds the robot has now [N*m]: ``min(upper, -lower)`` per joint."""
    return np.minimum(robot.torque_upper, -robot.torque_lower)


def with_point_mass(inertial: Inertial, mass: float, position: FloatArray) -> Inertial:
    """``inertial`` plus a point mass [kg] at ``position`` [m] (same frame); ``mass`` may be
    negative (a lighter motor than the one the link data include) while the total stays positive.
    """
    if abs(mass) <= NEGLIGIBLE_MASS:
        return inertial
    total = inertial.mass + mass
    if total <= 0.0:
        raise ModelError(f"a carried mass of {mass} kg leaves the link with {total} kg")
    position = np.asarray(position, dtype=float)
    com = (inertial.mass * inertial.com + mass * position) / total

    def steiner(m: float, offset: FloatArray) -> FloatArray:
        return m * (offset @ offset * np.eye(3) - np.outer(offset, offset))

    inertia = (
        inertial.inertia
        + steiner(inertial.mass, inertial.com - com)
        + steiner(mass, position - com)
    )
    return Inertial(total, com, inertia)


def carried_mass_positions(robot: RobotDescription) -> FloatArray:
    """(n, 3) where link i carries its extra mass [m], in joint i's frame: joint i+1's origin;
    the last link at the tool point (the layout of ``DesignParameters.carried_mass``)."""
    positions = [robot.joints[i + 1].placement[:3, 3] for i in range(robot.dof - 1)]
    positions.append(robot.tool_in_joint_frame)
    return np.array(positions)


def sized_robot(
    robot: RobotDescription,
    *,
    torque_bound: FloatArray,
    gear_ratio: FloatArray | None = None,
    rotor_inertia: FloatArray | None = None,
    carried_mass: FloatArray | None = None,
) -> RobotDescription:
    """``robot`` with symmetric joint-side bounds ``+-torque_bound`` [N*m] and, optionally, new
    gear ratios [-] (signs kept from ``robot``), motor-side rotor inertias [kg*m^2] and carried
    masses [kg] (added to link i at joint i+1's origin)."""
    n = robot.dof
    bound = np.asarray(torque_bound, dtype=float).reshape(n)
    ratios = robot.gear_ratios if gear_ratio is None else np.asarray(gear_ratio, dtype=float)
    ratios = np.sign(robot.gear_ratios) * np.abs(ratios)
    rotors = (
        robot.rotor_inertias if rotor_inertia is None else np.asarray(rotor_inertia, dtype=float)
    )
    carried = np.zeros(n) if carried_mass is None else np.asarray(carried_mass, dtype=float)
    positions = carried_mass_positions(robot)
    joints = []
    for i, joint in enumerate(robot.joints):
        actuator = replace(
            joint.actuator,
            gear_ratio=float(ratios[i]),
            rotor_inertia=float(rotors[i]),
            torque_lower=-float(bound[i]),
            torque_upper=float(bound[i]),
        )
        inertial = with_point_mass(joint.inertial, float(carried[i]), positions[i])
        joints.append(replace(joint, actuator=actuator, inertial=inertial))
    return replace(robot, joints=tuple(joints))
