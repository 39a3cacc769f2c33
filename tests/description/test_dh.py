"""DH -> RobotDescription: forward kinematics and link inertias against explicit DH products."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from description_support import random_configurations, write_yaml

from isodesign.description import load_robot
from isodesign.description.dh import DHRow, dh_joint_frames
from isodesign.description.robot import Inertial
from isodesign.errors import ModelError
from isodesign.reference.pinocchio_model import build_pinocchio_model

POSITION_TOLERANCE = 1e-12
INERTIA_TOLERANCE = 1e-12
CONFIGURATIONS = 20


def standard_dh_matrix(theta: float, d: float, a: float, alpha: float) -> np.ndarray:
    """Closed-form standard DH transform (Spong): Rz(theta) Tz(d) Tx(a) Rx(alpha)."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array(
        [
            [ct, -st * ca, st * sa, a * ct],
            [st, ct * ca, -ct * sa, a * st],
            [0, sa, ca, d],
            [0, 0, 0, 1],
        ]
    )


def modified_dh_matrix(theta: float, d: float, a: float, alpha: float) -> np.ndarray:
    """Closed-form modified DH transform (Craig): Rx(alpha) Tx(a) Rz(theta) Tz(d)."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array(
        [
            [ct, -st, 0, a],
            [st * ca, ct * ca, -sa, -sa * d],
            [st * sa, ct * sa, ca, ca * d],
            [0, 0, 0, 1],
        ]
    )


def random_dh_robot(
    convention: str, seed: int, dof: int = 6, prismatic: tuple[int, ...] = ()
) -> dict:
    rng = np.random.default_rng(seed)
    joints = []
    for i in range(dof):
        root = rng.normal(size=(3, 3))
        inertia = 0.01 * (root @ root.T + 0.1 * np.eye(3))
        moments = np.linalg.eigvalsh(inertia)
        if moments[0] + moments[1] < moments[2]:
            inertia = inertia + (moments[2] - moments[0] - moments[1]) * np.eye(3)
        joints.append(
            {
                "a": float(rng.uniform(-0.5, 0.5)),
                "alpha": float(rng.uniform(-np.pi, np.pi)),
                "d": float(rng.uniform(-0.5, 0.5)),
                "offset": float(rng.uniform(-np.pi, np.pi)),
                "mass": float(rng.uniform(0.1, 5.0)),
                "com": rng.uniform(-0.2, 0.2, 3).tolist(),
                "inertia": inertia.tolist(),
                "gear_ratio": float(rng.uniform(20.0, 150.0)),
                "rotor_inertia": float(rng.uniform(1e-6, 1e-4)),
                "motor_torque_bound": float(rng.uniform(0.1, 2.0)),
            }
        )
        if i in prismatic:
            joints[-1].update(type="prismatic", limits=[-0.5, 0.5])
    return {
        "name": f"random {convention}",
        "dh": convention,
        "tool": [0.05, -0.02, 0.1],
        "joints": joints,
    }


def explicit_link_poses(data: dict, q: np.ndarray) -> list[np.ndarray]:
    """Base-frame pose of every DH link frame, by the explicit product of DH matrices."""
    matrix = standard_dh_matrix if data["dh"] == "standard" else modified_dh_matrix
    pose, poses = np.eye(4), []
    for joint, value in zip(data["joints"], q, strict=True):
        if joint.get("type") == "prismatic":  # the variable is d, the angle is the offset
            theta, d = joint["offset"], joint["d"] + value
        else:
            theta, d = value + joint["offset"], joint["d"]
        pose = pose @ matrix(theta, d, joint["a"], joint["alpha"])
        poses.append(pose)
    return poses


@pytest.mark.parametrize("prismatic", [(), (1, 4)])
@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_tool_position_matches_explicit_dh_product(tmp_path, convention, prismatic):
    data = random_dh_robot(convention, seed=11, prismatic=prismatic)
    robot = load_robot(write_yaml(tmp_path, data))
    reference = build_pinocchio_model(robot)
    tool = np.array([*data["tool"], 1.0])
    for q in random_configurations(CONFIGURATIONS, robot.dof, seed=5):
        pin.framesForwardKinematics(reference.model, reference.data, q)
        expected = (explicit_link_poses(data, q)[-1] @ tool)[:3]
        actual = reference.data.oMf[reference.tool_frame_id].translation
        np.testing.assert_allclose(actual, expected, rtol=0, atol=POSITION_TOLERANCE)


@pytest.mark.parametrize("prismatic", [(), (0, 3)])
@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_link_inertias_in_base_frame_match_explicit_dh_product(tmp_path, convention, prismatic):
    """Each link's COM and rotational inertia, given in its DH frame, land where the DH product puts them."""
    data = random_dh_robot(convention, seed=12, prismatic=prismatic)
    robot = load_robot(write_yaml(tmp_path, data))
    reference = build_pinocchio_model(robot)
    for q in random_configurations(5, robot.dof, seed=6):
        pin.forwardKinematics(reference.model, reference.data, q)
        total_mass, weighted_com = 0.0, np.zeros(3)
        for i, (joint, pose) in enumerate(
            zip(data["joints"], explicit_link_poses(data, q), strict=True)
        ):
            world = reference.data.oMi[i + 1].act(reference.model.inertias[i + 1])
            rotation = pose[:3, :3]
            com = rotation @ np.array(joint["com"]) + pose[:3, 3]
            np.testing.assert_allclose(world.lever, com, atol=POSITION_TOLERANCE)
            np.testing.assert_allclose(
                world.inertia,
                rotation @ np.array(joint["inertia"]) @ rotation.T,
                atol=INERTIA_TOLERANCE,
            )
            total_mass += joint["mass"]
            weighted_com += joint["mass"] * com
        np.testing.assert_allclose(
            pin.centerOfMass(reference.model, reference.data, q),
            weighted_com / total_mass,
            atol=POSITION_TOLERANCE,
        )


def test_standard_frames_follow_the_robot_convention():
    """Standard DH: P_1 = I, P_i = L_{i-1}, link frame L_i, inertial re-expressed by L_i."""
    inertial = Inertial(1.0, np.array([0.1, 0.2, 0.3]), np.diag([1.0, 2.0, 2.5]))
    rows = [DHRow(0.3, np.pi / 2, 0.1, 0.2, inertial), DHRow(0.4, 0.0, 0.0, 0.0, inertial)]
    first, second = dh_joint_frames(rows, "standard")
    link1 = standard_dh_matrix(0.2, 0.1, 0.3, np.pi / 2)
    np.testing.assert_array_equal(first.placement, np.eye(4))
    np.testing.assert_allclose(first.link_frame, link1, atol=POSITION_TOLERANCE)
    np.testing.assert_allclose(second.placement, link1, atol=POSITION_TOLERANCE)
    np.testing.assert_allclose(
        first.inertial.com, (link1 @ [0.1, 0.2, 0.3, 1.0])[:3], atol=POSITION_TOLERANCE
    )
    np.testing.assert_array_equal(first.axis, [0.0, 0.0, 1.0])


def test_modified_frames_are_the_link_frames():
    inertial = Inertial(1.0, np.array([0.1, 0.2, 0.3]), np.diag([1.0, 2.0, 2.5]))
    (frames,) = dh_joint_frames([DHRow(0.3, -np.pi / 2, 0.1, 0.2, inertial)], "modified")
    np.testing.assert_allclose(
        frames.placement, modified_dh_matrix(0.2, 0.1, 0.3, -np.pi / 2), atol=POSITION_TOLERANCE
    )
    np.testing.assert_array_equal(frames.link_frame, np.eye(4))
    assert frames.inertial is inertial


def test_unknown_convention_is_rejected():
    with pytest.raises(ModelError, match="unknown DH convention 'craig'"):
        dh_joint_frames([], "craig")  # type: ignore[arg-type]


def test_planar3_reaches_the_sum_of_link_lengths():
    robot = load_robot("planar3")
    reference = build_pinocchio_model(robot)
    pin.framesForwardKinematics(reference.model, reference.data, np.zeros(3))
    np.testing.assert_allclose(
        reference.data.oMf[reference.tool_frame_id].translation,
        [1.1, 0.0, 0.0],
        atol=POSITION_TOLERANCE,
    )


def test_a_prismatic_dh_joint_needs_its_stroke(tmp_path):
    from isodesign.errors import ConfigError

    data = random_dh_robot("modified", seed=13, prismatic=(2,))
    del data["joints"][2]["limits"]
    with pytest.raises(ConfigError, match=r"joints\.3: a prismatic joint needs limits"):
        load_robot(write_yaml(tmp_path, data))


def test_degrees_leave_prismatic_joints_in_metres(tmp_path):
    robot = load_robot(write_yaml(tmp_path, random_dh_robot("standard", seed=14, prismatic=(1,))))
    np.testing.assert_allclose(
        robot.from_degrees(np.array([90.0, 0.25, 180.0, 0.0, 0.0, 0.0])),
        [np.pi / 2, 0.25, np.pi, 0.0, 0.0, 0.0],
        rtol=1e-15,
    )
