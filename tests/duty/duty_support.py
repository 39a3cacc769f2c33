"""Robots and cycles shared by the duty-cycle tests."""

from __future__ import annotations

import warnings
from dataclasses import replace

import numpy as np

from isodesign.description.robot import Actuator, Inertial, Joint, RobotDescription
from isodesign.duty.trajectory import Trajectory

PENDULUM_MASS = 3.0
PENDULUM_LENGTH = 0.4
PENDULUM_INERTIA = 0.02
GRAVITY = 9.81


def puma() -> RobotDescription:
    from isodesign.description import load_robot

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the AKB link-3 triangle-inequality warning
        return load_robot("puma560")


def pendulum(gear: float = 50.0, rotor: float = 2e-5) -> RobotDescription:
    """One revolute joint about z, the link's centre of mass at ``PENDULUM_LENGTH`` along x,
    gravity along -y: ``tau = (I_zz + m l^2 + G^2 J_m) qdd + m g l cos q``."""
    joint = Joint(
        name="j1",
        placement=np.eye(4),
        axis=np.array([0.0, 0.0, 1.0]),
        inertial=Inertial(
            PENDULUM_MASS,
            np.array([PENDULUM_LENGTH, 0.0, 0.0]),
            np.diag([0.01, 0.015, PENDULUM_INERTIA]),
        ),
        actuator=Actuator(gear, rotor, -100.0, 100.0),
    )
    return RobotDescription(
        name="pendulum", joints=(joint,), gravity=np.array([0.0, -GRAVITY, 0.0])
    )


def pendulum_inertia(robot: RobotDescription) -> float:
    """``I_zz + m l^2 + G^2 J_m`` [kg*m^2] of :func:`pendulum`."""
    return (
        PENDULUM_INERTIA
        + PENDULUM_MASS * PENDULUM_LENGTH**2
        + robot.joints[0].actuator.reflected_inertia
    )


def sine_cycle(amplitude: float, omega: float, samples: int, offset: float = 0.0) -> Trajectory:
    """One period of ``q = offset + A sin(omega t)`` at ``samples`` + 1 uniform samples."""
    t = np.linspace(0.0, 2 * np.pi / omega, samples + 1)
    q = offset + amplitude * np.sin(omega * t)
    qd = amplitude * omega * np.cos(omega * t)
    qdd = -amplitude * omega**2 * np.sin(omega * t)
    return Trajectory("sine", t, q[:, None], qd[:, None], qdd[:, None], None)


def random_motion(dof: int, count: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return (
        rng.uniform(-np.pi, np.pi, (count, dof)),
        rng.normal(0.0, 2.0, (count, dof)),
        rng.normal(0.0, 5.0, (count, dof)),
    )


def with_lumped_masses(robot: RobotDescription, carried: np.ndarray) -> RobotDescription:
    """``robot`` with point masses ``carried[i]`` [kg] built into link i at joint i+1's origin
    (the tool point on the last link): what ``DesignParameters.carried_mass`` stands for."""
    joints = list(robot.joints)
    for i, joint in enumerate(joints):
        at = (
            robot.joints[i + 1].placement[:3, 3] if i + 1 < robot.dof else robot.tool_in_joint_frame
        )
        link, mass = joint.inertial, float(carried[i])
        total = link.mass + mass
        com = (link.mass * link.com + mass * at) / total

        def steiner(m: float, offset: np.ndarray) -> np.ndarray:
            return m * (offset @ offset * np.eye(3) - np.outer(offset, offset))

        inertia = link.inertia + steiner(link.mass, link.com - com) + steiner(mass, at - com)
        joints[i] = replace(joint, inertial=Inertial(total, com, inertia))
    return replace(robot, joints=tuple(joints))
