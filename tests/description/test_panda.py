"""The built-in Franka Panda: its DH table against the example-robot-data Panda URDF."""

from __future__ import annotations

import warnings

import numpy as np
import pinocchio as pin
import pytest
from description_support import random_configurations
from robot_support import PANDA_URDF_SUFFIX, example_robot_urdf

from isodesign.description import load_robot
from isodesign.description.robot import RobotDescription
from isodesign.reference.pinocchio_model import build_pinocchio_model

KINEMATICS_TOLERANCE = 1e-6
CONFIGURATIONS = 20


@pytest.fixture(scope="module")
def panda() -> RobotDescription:
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the identified inertias are physically consistent
        return load_robot("panda")


@pytest.fixture(scope="module")
def urdf_model() -> pin.Model:
    return pin.buildModelFromUrdf(str(example_robot_urdf(PANDA_URDF_SUFFIX)))


def test_panda_is_a_seven_joint_arm_with_the_full_task(panda: RobotDescription) -> None:
    assert panda.dof == 7
    assert str(panda.task) == "vx,vy,vz,wx,wy,wz"
    np.testing.assert_array_equal(panda.rotor_inertias, np.zeros(7))


def test_every_link_frame_and_the_flange_match_the_urdf(
    panda: RobotDescription, urdf_model: pin.Model
) -> None:
    """Frame i of the DH table is the URDF's panda_link{i}; the tool point is panda_link8."""
    ours = build_pinocchio_model(panda)
    data = urdf_model.createData()
    fingers = np.zeros(urdf_model.nq - panda.dof)
    for q in random_configurations(CONFIGURATIONS, panda.dof, seed=41):
        pin.framesForwardKinematics(ours.model, ours.data, q)
        pin.framesForwardKinematics(urdf_model, data, np.concatenate([q, fingers]))
        for i in range(1, 8):
            np.testing.assert_allclose(
                ours.data.oMi[i].homogeneous,
                data.oMf[urdf_model.getFrameId(f"panda_link{i}")].homogeneous,
                atol=KINEMATICS_TOLERANCE,
            )
        np.testing.assert_allclose(
            ours.data.oMf[ours.tool_frame_id].translation,
            data.oMf[urdf_model.getFrameId("panda_link8")].translation,
            atol=KINEMATICS_TOLERANCE,
        )


def test_limits_and_drives_match_the_urdf(panda: RobotDescription, urdf_model: pin.Model) -> None:
    arm = slice(0, panda.dof)
    np.testing.assert_allclose(
        panda.joint_limits,
        np.column_stack([urdf_model.lowerPositionLimit[arm], urdf_model.upperPositionLimit[arm]]),
        atol=1e-12,
    )
    np.testing.assert_allclose(panda.torque_upper, urdf_model.effortLimit[arm], atol=1e-12)
    np.testing.assert_allclose(panda.torque_lower, -urdf_model.effortLimit[arm], atol=1e-12)
    speeds = [j.actuator.motor_speed_max / abs(j.actuator.gear_ratio) for j in panda.joints]
    np.testing.assert_allclose(speeds, urdf_model.velocityLimit[arm], atol=1e-12)


def test_identified_masses_hold_the_arm_against_gravity(panda: RobotDescription) -> None:
    """At a ready pose every joint holds gravity with torque to spare."""
    reference = build_pinocchio_model(panda)
    start = np.array([0.0, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4])
    gravity = pin.computeGeneralizedGravity(reference.model, reference.data, start)
    assert np.all(np.abs(gravity) < panda.torque_upper)
    assert abs(gravity[1]) > 1.0  # the shoulder carries the arm
