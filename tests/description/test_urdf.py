"""URDF robot files: the UR5 of example-robot-data against pinocchio's own URDF model, and errors."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml
from description_support import random_configurations
from robot_support import ur5_urdf_path

from isodesign.description import DrivesNotStatedNotice, load_robot
from isodesign.errors import ConfigError
from isodesign.reference.pinocchio_model import build_pinocchio_model

POSITION_TOLERANCE = 1e-12
DYNAMICS_TOLERANCE = 1e-10
CONFIGURATIONS = 20
UR5_EFFORT = [150.0, 150.0, 150.0, 28.0, 28.0, 28.0]


def write_robot(
    directory: Path, urdf: str | Path, tip: str, joints: list | None = None, **extra
) -> Path:
    data = {"name": "urdf arm", "urdf": str(urdf), "tip": tip, **extra}
    if joints is not None:
        data["joints"] = joints
    path = directory / "robot.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def expect_error(path: Path, key: str, match: str) -> None:
    with pytest.raises(ConfigError, match=re.escape(f"{path}: {key}: ") + match) as info:
        load_robot(path)
    assert info.value.key == key


@pytest.fixture(scope="module")
def ur5() -> Path:
    return ur5_urdf_path()


@pytest.mark.parametrize("tip", ["tool0", "ee_link"])
def test_ur5_tip_position_matches_pinocchio_urdf_model(tmp_path, ur5, tip):
    tool = np.array([0.03, -0.02, 0.1])
    robot = load_robot(write_robot(tmp_path, ur5, tip, tool=tool.tolist()))
    assert robot.dof == 6
    ours = build_pinocchio_model(robot)
    urdf_model = pin.buildModelFromUrdf(str(ur5))
    urdf_data = urdf_model.createData()
    tip_id = urdf_model.getFrameId(tip)
    for q in random_configurations(CONFIGURATIONS, 6, seed=21):
        pin.framesForwardKinematics(ours.model, ours.data, q)
        pin.framesForwardKinematics(urdf_model, urdf_data, q)
        np.testing.assert_allclose(
            ours.data.oMf[ours.tool_frame_id].translation,
            urdf_data.oMf[tip_id].act(tool),
            rtol=0,
            atol=POSITION_TOLERANCE,
        )


def test_ur5_dynamics_match_and_defaults_come_from_the_urdf(tmp_path, ur5):
    robot = load_robot(write_robot(tmp_path, ur5, "tool0"))
    urdf_model = pin.buildModelFromUrdf(str(ur5))
    assert [j.name for j in robot.joints] == list(urdf_model.names[1:])
    np.testing.assert_array_equal(robot.torque_upper, UR5_EFFORT)
    np.testing.assert_array_equal(robot.torque_upper, urdf_model.effortLimit)
    np.testing.assert_array_equal(robot.torque_lower, -np.array(UR5_EFFORT))
    np.testing.assert_array_equal(robot.joint_limits[:, 0], urdf_model.lowerPositionLimit)
    np.testing.assert_array_equal(robot.gear_ratios, np.ones(6))
    np.testing.assert_array_equal(robot.rotor_inertias, np.zeros(6))
    ours = build_pinocchio_model(robot)
    urdf_model.gravity.linear = np.array(robot.gravity)
    urdf_data = urdf_model.createData()
    for q in random_configurations(5, 6, seed=22):
        np.testing.assert_allclose(
            pin.crba(ours.model, ours.data, q),
            pin.crba(urdf_model, urdf_data, q),
            atol=DYNAMICS_TOLERANCE,
        )
        np.testing.assert_allclose(
            pin.computeGeneralizedGravity(ours.model, ours.data, q),
            pin.computeGeneralizedGravity(urdf_model, urdf_data, q),
            atol=DYNAMICS_TOLERANCE,
        )


def test_ur5_actuator_keys(tmp_path, ur5):
    joints = [
        {"gear_ratio": -100.0, "rotor_inertia": 1e-5, "motor_torque_bound": 1.5} for _ in range(6)
    ]
    joints[0] = {
        "name": "shoulder_pan_joint",
        "joint_torque_bound": [-120.0, 100.0],
        "limits": [-1.0, 1.0],
    }
    robot = load_robot(write_robot(tmp_path, ur5, "tool0", joints))
    np.testing.assert_allclose(robot.torque_upper, [100.0, *[150.0] * 5], rtol=1e-15)
    np.testing.assert_allclose(robot.torque_lower, [-120.0, *[-150.0] * 5], rtol=1e-15)
    np.testing.assert_allclose(
        [j.actuator.reflected_inertia for j in robot.joints[1:]], 0.1, rtol=1e-12
    )
    assert robot.joints[0].limits == (-1.0, 1.0)


def test_urdf_path_is_relative_to_the_robot_file(tmp_path, ur5):
    (tmp_path / "robots").mkdir()
    (tmp_path / "urdf").mkdir()
    (tmp_path / "urdf" / "ur5.urdf").write_text(ur5.read_text())
    path = write_robot(tmp_path / "robots", "../urdf/ur5.urdf", "tool0")
    assert load_robot(path).dof == 6


# --- small hand-written URDFs ---------------------------------------------------------------

LINK = """<link name="{name}"><inertial><origin xyz="0.1 0 0" rpy="0 0 0"/><mass value="1.0"/>
<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>"""
JOINT = """<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>
<origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>{limit}</joint>"""


def write_urdf(directory: Path, joints: list[dict]) -> Path:
    """A URDF from joint specs (name, kind, parent, child; optional xyz, rpy, axis, effort)."""
    links = {"base"} | {j["child"] for j in joints}
    body = [LINK.format(name=name) for name in sorted(links)]
    for j in joints:
        effort = j.get("effort", 10.0)
        limit = (
            ""
            if j["kind"] == "continuous" and effort is None
            else (f'<limit lower="-2" upper="2" effort="{effort or 0}" velocity="3"/>')
        )
        body.append(
            JOINT.format(
                name=j["name"],
                kind=j["kind"],
                parent=j["parent"],
                child=j["child"],
                xyz=j.get("xyz", "0.2 0 0.1"),
                rpy=j.get("rpy", "0.3 0 0"),
                axis=j.get("axis", "0 0 1"),
                limit=limit,
            )
        )
    path = directory / "arm.urdf"
    path.write_text('<robot name="arm">' + "\n".join(body) + "</robot>")
    return path


def chain(*kinds: str, **override) -> list[dict]:
    parents = ["base"] + [f"link{i}" for i in range(1, len(kinds))]
    return [
        {"name": f"j{i + 1}", "kind": kind, "parent": parent, "child": f"link{i + 1}", **override}
        for i, (kind, parent) in enumerate(zip(kinds, parents, strict=True))
    ]


def test_unaligned_and_continuous_axes_match_pinocchio(tmp_path):
    joints = chain("revolute", "continuous", "revolute")
    joints[0]["axis"] = "0 0.6 0.8"
    joints[1]["axis"] = "1 1 0"
    urdf = write_urdf(tmp_path, joints)
    robot = load_robot(write_robot(tmp_path, urdf, "link3", task="vx,vy,vz"))
    assert robot.joints[1].limits is None
    np.testing.assert_allclose(robot.joints[0].axis, [0.0, 0.6, 0.8], atol=1e-15)
    ours = build_pinocchio_model(robot)
    urdf_model = pin.buildModelFromUrdf(str(urdf))
    urdf_data = urdf_model.createData()
    for q in random_configurations(CONFIGURATIONS, 3, seed=23):
        q_urdf = np.array([q[0], np.cos(q[1]), np.sin(q[1]), q[2]])
        pin.framesForwardKinematics(ours.model, ours.data, q)
        pin.framesForwardKinematics(urdf_model, urdf_data, q_urdf)
        np.testing.assert_allclose(
            ours.data.oMf[ours.tool_frame_id].translation,
            urdf_data.oMf[urdf_model.getFrameId("link3")].translation,
            atol=POSITION_TOLERANCE,
        )


def test_urdf_file_not_found(tmp_path):
    expect_error(write_robot(tmp_path, "missing.urdf", "tool0"), "urdf", "URDF file not found")


def test_tip_frame_not_found(tmp_path):
    urdf = write_urdf(tmp_path, chain("revolute", "revolute"))
    expect_error(
        write_robot(tmp_path, urdf, "flange"),
        "tip",
        r"frame 'flange' not found in the URDF \(links: .*link2",
    )


def test_urdf_needs_tip(tmp_path):
    path = tmp_path / "robot.yaml"
    path.write_text("name: x\nurdf: arm.urdf\n")
    expect_error(path, "tip", "missing required key")


def test_prismatic_joint_slides_along_its_urdf_axis(tmp_path):
    joints = chain("revolute", "prismatic")
    joints[1]["axis"] = "0 0.6 0.8"
    urdf = write_urdf(tmp_path, joints)
    robot = load_robot(write_robot(tmp_path, urdf, "link2", task="vx,vy"))
    assert [j.kind for j in robot.joints] == ["revolute", "prismatic"]
    assert robot.joints[1].limits == (-2.0, 2.0)  # metres
    ours = build_pinocchio_model(robot)
    urdf_model = pin.buildModelFromUrdf(str(urdf))
    urdf_data = urdf_model.createData()
    for q in random_configurations(CONFIGURATIONS, 2, seed=24):
        pin.framesForwardKinematics(ours.model, ours.data, q)
        pin.framesForwardKinematics(urdf_model, urdf_data, q)
        np.testing.assert_allclose(
            ours.data.oMf[ours.tool_frame_id].translation,
            urdf_data.oMf[urdf_model.getFrameId("link2")].translation,
            atol=POSITION_TOLERANCE,
        )


def test_other_joint_types_on_the_path_are_rejected(tmp_path):
    urdf = write_urdf(tmp_path, chain("revolute", "planar"))
    expect_error(write_robot(tmp_path, urdf, "link2"), "urdf", "joint 'j2' is a JointModelPlanar")


def test_joint_count_must_match_the_chain(tmp_path):
    urdf = write_urdf(tmp_path, chain("revolute", "revolute"))
    path = write_robot(tmp_path, urdf, "link2", [{"gear_ratio": 10.0}])
    expect_error(path, "joints", r"1 entries, but the chain to 'link2' has 2 joints \['j1', 'j2'\]")


def test_joint_name_must_match_the_urdf(tmp_path):
    urdf = write_urdf(tmp_path, chain("revolute", "revolute"))
    path = write_robot(tmp_path, urdf, "link2", [{}, {"name": "elbow"}])
    expect_error(path, "joints.2.name", "'elbow' does not match URDF joint 2 of the chain, 'j2'")


def test_inertial_keys_are_not_allowed_with_urdf(tmp_path):
    urdf = write_urdf(tmp_path, chain("revolute", "revolute"))
    path = write_robot(tmp_path, urdf, "link2", [{"mass": 1.0}, {}])
    expect_error(path, "joints.1.mass", "unknown key")


def test_missing_effort_limit_needs_a_bound(tmp_path):
    urdf = write_urdf(tmp_path, chain("revolute", "continuous", effort=None))
    expect_error(
        write_robot(tmp_path, urdf, "link2"),
        "joints.1",
        "the URDF gives joint 'j1' no effort limit",
    )
    fixed = write_robot(
        tmp_path,
        urdf,
        "link2",
        [{"joint_torque_bound": 5.0}, {"joint_torque_bound": 2.0}],
        task="vx,vy",
    )
    np.testing.assert_array_equal(load_robot(fixed).torque_upper, [5.0, 2.0])


def test_malformed_urdf_is_a_config_error(tmp_path):
    urdf = tmp_path / "arm.urdf"
    urdf.write_text("<robot name='arm'><link name='base'>")
    expect_error(write_robot(tmp_path, urdf, "base"), "urdf", "pinocchio cannot read")


def test_tip_fixed_to_the_base_is_rejected(tmp_path):
    urdf = write_urdf(tmp_path, chain("revolute"))
    expect_error(write_robot(tmp_path, urdf, "base"), "tip", "frame 'base' is fixed to the base")


def test_a_prismatic_urdf_joint_without_limits_needs_a_stroke(tmp_path):
    urdf = write_urdf(tmp_path, chain("revolute", "prismatic"))
    text = urdf.read_text().replace('lower="-2" upper="2" ', "", 2)
    urdf.write_text(text)
    path = write_robot(tmp_path, urdf, "link2", task="vx,vy")
    expect_error(path, "joints.2", "the URDF gives prismatic joint 'j2' no finite limits")
    fixed = write_robot(tmp_path, urdf, "link2", [{}, {"limits": [0.0, 0.3]}], task="vx,vy")
    assert load_robot(fixed).joints[1].limits == (0.0, 0.3)


def test_the_test_run_silences_the_drives_notice_but_pytest_warns_still_sees_it(tmp_path, ur5):
    """pyproject.toml ignores the notice in test output; a test that checks it still gets it."""
    path = write_robot(tmp_path, ur5, "tool0")
    with warnings.catch_warnings(record=True) as caught:
        load_robot(path)  # under the test run's filters, which ignore the notice
    assert not [w for w in caught if issubclass(w.category, DrivesNotStatedNotice)]
    with pytest.warns(DrivesNotStatedNotice, match="joints: not given"):
        load_robot(path)
