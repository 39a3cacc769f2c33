"""Shared helpers of the analysis tests: hand-built robots and torques through pinocchio rnea."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from robot_support import random_arm as shared_random_arm

from isodesign.description.robot import Actuator, Inertial, Joint, RobotDescription

# Modified DH (alpha_{i-1}, a_{i-1}, d_i) and drives of the AKB PUMA 560 (docs/method.md, *The PUMA 560 data*).
_PUMA_DH = [
    (0.0, 0.0, 0.0),
    (-np.pi / 2, 0.0, 0.2435),
    (0.0, 0.4318, -0.0934),
    (np.pi / 2, -0.0203, 0.4331),
    (-np.pi / 2, 0.0, 0.0),
    (np.pi / 2, 0.0, 0.0),
]
_PUMA_LINKS = [
    (0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.35)),
    (17.40, (0.068, 0.006, -0.016), (0.130, 0.524, 0.539)),
    (4.80, (0.0, -0.070, 0.014), (0.066, 0.0125, 0.086)),
    (0.82, (0.0, 0.0, -0.019), (1.8e-3, 1.8e-3, 1.3e-3)),
    (0.34, (0.0, 0.0, 0.0), (0.3e-3, 0.3e-3, 0.4e-3)),
    (0.09, (0.0, 0.0, 0.032), (0.15e-3, 0.15e-3, 0.04e-3)),
]
_PUMA_DRIVES = [
    (-62.61, 1.14, 1.45),
    (107.8, 4.71, 1.70),
    (-53.71, 0.83, 1.62),
    (76.04, 0.200, 0.30),
    (71.92, 0.179, 0.27),
    (76.69, 0.193, 0.26),
]


def _mdh_placement(alpha: float, a: float, d: float) -> np.ndarray:
    rot_x = np.eye(4)
    rot_x[1:3, 1:3] = [[np.cos(alpha), -np.sin(alpha)], [np.sin(alpha), np.cos(alpha)]]
    shift = np.eye(4)
    shift[0, 3] = a
    lift = np.eye(4)
    lift[2, 3] = d
    return rot_x @ shift @ lift


def puma_by_hand() -> RobotDescription:
    """The AKB PUMA 560 built directly from the reference tables (independent of the loader)."""
    joints = []
    for i, ((alpha, a, d), (mass, com, moments), (gear, at_joint, motor_bound)) in enumerate(
        zip(_PUMA_DH, _PUMA_LINKS, _PUMA_DRIVES, strict=True)
    ):
        bound = abs(gear) * motor_bound
        joints.append(
            Joint(
                name=f"joint{i + 1}",
                placement=_mdh_placement(alpha, a, d),
                axis=np.array([0.0, 0.0, 1.0]),
                inertial=Inertial(mass, np.array(com), np.diag(moments)),
                actuator=Actuator(gear, at_joint / gear**2, -bound, bound),
            )
        )
    return RobotDescription("puma560-by-hand", tuple(joints))


def random_arm(seed: int) -> RobotDescription:
    """A general 6R arm with asymmetric torque bounds (lower = -0.7 upper) and gravity along -z,
    strong enough to hold itself everywhere."""
    return shared_random_arm(
        seed, lower_ratio=0.7, upper_range=(150.0, 300.0), gravity=(0.0, 0.0, -9.81)
    )


WELL_CONDITIONED = np.array([0.3, -0.9, 0.5, 0.4, 0.8, -0.3])
"""A PUMA configuration away from every singularity [rad]."""

WRIST_SINGULAR = np.array([0.3, -0.9, 0.5, 0.4, 0.0, -0.3])
"""PUMA wrist singularity q5 = 0 [rad]."""

BOUND_TOLERANCE = 1e-9
"""Relative slack allowed on a torque bound when checking feasibility [-]."""


def joint_torques(
    robot: RobotDescription, q: np.ndarray, theta: np.ndarray, theta_dot: np.ndarray
) -> np.ndarray:
    """(K, n) torques from pinocchio rnea at operational velocities/accelerations (K, 6).

    Uses ``qd = J^-1 theta`` and ``qdd = J^-1 (theta_dot - Jdot qd)``: the full dynamics,
    sharing nothing with the analysis beyond the pinocchio model.
    """
    from isodesign.reference.pinocchio_model import build_pinocchio_model

    reference = build_pinocchio_model(robot)
    model, data, frame = reference.model, reference.data, reference.tool_frame_id
    jacobian = pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL_WORLD_ALIGNED)
    torques = []
    for velocity, acceleration in zip(np.atleast_2d(theta), np.atleast_2d(theta_dot), strict=True):
        qd = np.linalg.solve(jacobian, velocity)
        pin.forwardKinematics(model, data, q, qd, np.zeros(model.nv))
        bias = pin.getFrameClassicalAcceleration(model, data, frame, pin.LOCAL_WORLD_ALIGNED).vector
        qdd = np.linalg.solve(jacobian, acceleration - bias)
        torques.append(np.array(pin.rnea(model, data, q, qd, qdd)))
    return np.array(torques)


def within_bounds(robot: RobotDescription, torques: np.ndarray) -> np.ndarray:
    """(K,) True where every joint torque respects its bounds (up to BOUND_TOLERANCE)."""
    slack = BOUND_TOLERANCE * np.maximum(np.abs(robot.torque_lower), np.abs(robot.torque_upper))
    return np.all(
        (torques >= robot.torque_lower - slack) & (torques <= robot.torque_upper + slack), axis=1
    )


def unit_directions(rng: np.random.Generator, count: int, dimension: int = 3) -> np.ndarray:
    """(count, dimension) uniformly random unit vectors."""
    vectors = rng.normal(size=(count, dimension))
    return vectors / np.linalg.norm(vectors, axis=1, keepdims=True)
