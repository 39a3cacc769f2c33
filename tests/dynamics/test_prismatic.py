"""Prismatic joints: a SCARA-like arm (R, R, P, R) in DH and URDF files against pinocchio."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml
from dynamics_support import agree_with_pinocchio, close, samples, value
from robot_support import SEED, random_arm

from isodesign.description import load_robot
from isodesign.description.robot import RobotDescription
from isodesign.dynamics.symbolic import build_symbolic_model
from isodesign.reference.pinocchio_model import build_pinocchio_model

SCREW_LEAD = 0.02
"""Lead of the test arm's ball screw [m per motor turn]: gear ratio 2 pi / lead [rad/m]."""

LINK = {"com": [-0.15, 0.0, 0.02], "inertia": [0.004, 0.03, 0.03, 0.0, 0.001, 0.0]}


def scara_file(directory: Path, convention: str) -> Path:
    """A SCARA-like arm: two vertical revolute joints, a vertical screw, a wrist roll."""
    revolute = {"gear_ratio": 80.0, "rotor_inertia": 3e-5, "motor_torque_bound": 1.2}
    screw = {
        "type": "prismatic",
        "limits": [0.0, 0.25],
        "gear_ratio": f"2*pi/{SCREW_LEAD}",
        "rotor_inertia": 2e-5,
        "motor_torque_bound": 0.8,
    }
    if convention == "standard":
        rows = [
            {"a": 0.35, "alpha": 0.0, "d": 0.4, "mass": 6.0, **LINK},
            {"a": 0.30, "alpha": "pi", "d": 0.05, "mass": 4.0, **LINK},
            {"a": 0.0, "alpha": 0.0, "d": 0.1, "offset": 0.3, "mass": 1.5, **LINK},
            {"a": 0.0, "alpha": 0.0, "d": 0.08, "mass": 0.5, **LINK},
        ]
    else:
        rows = [
            {"a": 0.0, "alpha": 0.0, "d": 0.4, "mass": 6.0, **LINK},
            {"a": 0.35, "alpha": 0.0, "d": 0.05, "mass": 4.0, **LINK},
            {"a": 0.30, "alpha": "pi", "d": 0.1, "offset": 0.3, "mass": 1.5, **LINK},
            {"a": 0.0, "alpha": 0.0, "d": 0.08, "mass": 0.5, **LINK},
        ]
    drives = [revolute, revolute, screw, revolute]
    joints = [{**row, **drive} for row, drive in zip(rows, drives, strict=True)]
    data = {
        "name": f"scara {convention}",
        "dh": convention,
        "task": ["vx", "vy", "vz", "wz"],
        "tool": [0.0, 0.0, 0.05],
        "joints": joints,
    }
    path = directory / f"scara_{convention}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


@pytest.fixture(scope="module", params=["standard", "modified"])
def scara(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory):
    return load_robot(scara_file(tmp_path_factory.mktemp("scara"), request.param))


def test_scara_file_reads_the_screw_as_prismatic(scara: RobotDescription) -> None:
    assert [j.kind for j in scara.joints] == ["revolute", "revolute", "prismatic", "revolute"]
    assert str(scara.task) == "vx,vy,vz,wz"
    screw = scara.joints[2].actuator
    gear = 2 * np.pi / SCREW_LEAD
    np.testing.assert_allclose(screw.gear_ratio, gear, rtol=1e-15)
    np.testing.assert_allclose(screw.torque_upper, gear * 0.8, rtol=1e-15)  # N
    np.testing.assert_allclose(screw.reflected_inertia, gear**2 * 2e-5, rtol=1e-15)  # kg
    assert scara.joints[2].limits == (0.0, 0.25)


def test_scara_terms_agree_with_pinocchio(scara: RobotDescription) -> None:
    """A, J, g, b = C qd and Jdot qd to 1e-9 at 50 seeded configurations and velocities."""
    reference = build_pinocchio_model(scara)
    assert reference.model.joints[3].shortname() in ("JointModelPZ", "JointModelPrismaticUnaligned")
    agree_with_pinocchio(build_symbolic_model(scara), reference.model, reference.tool_frame_id)


def test_scara_screw_carries_the_weight_and_the_task_rows_span(scara: RobotDescription) -> None:
    """Every axis is vertical: the screw holds the weight beyond it, wx and wy stay zero, and
    the four task rows of J have full rank."""
    model = build_symbolic_model(scara)
    rows = list(scara.task.rows)
    beyond = sum(j.inertial.mass for j in scara.joints[2:])
    for q in samples(scara.dof, SEED + 3)[0]:
        gravity = value(model.gravity, q, model.nominal).ravel()
        close(abs(gravity[2]), beyond * 9.81)
        close(gravity[[0, 1, 3]], np.zeros(3))
        jacobian = value(model.jacobian, q)
        close(jacobian[3:5], np.zeros((2, scara.dof)))
        assert np.linalg.matrix_rank(jacobian[rows]) == 4


def test_standard_and_modified_scara_are_the_same_arm(tmp_path: Path) -> None:
    standard = build_symbolic_model(load_robot(scara_file(tmp_path, "standard")))
    modified = build_symbolic_model(load_robot(scara_file(tmp_path, "modified")))
    for q in samples(4, SEED + 4)[0][:10]:
        close(value(standard.jacobian, q)[:3], value(modified.jacobian, q)[:3])


SCARA_URDF = """<robot name="scara">
<link name="base"/>
<link name="arm1"><inertial><origin xyz="0.17 0 0.02"/><mass value="6"/>
  <inertia ixx="0.004" iyy="0.03" izz="0.03" ixy="0" ixz="0.001" iyz="0"/></inertial></link>
<link name="arm2"><inertial><origin xyz="0.15 0.01 0"/><mass value="4"/>
  <inertia ixx="0.003" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
<link name="quill"><inertial><origin xyz="0 0 0.1"/><mass value="1.5"/>
  <inertia ixx="0.005" iyy="0.005" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial></link>
<link name="flange"><inertial><origin xyz="0 0.01 -0.02"/><mass value="0.5"/>
  <inertia ixx="0.0004" iyy="0.0004" izz="0.0002" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="shoulder" type="revolute"><parent link="base"/><child link="arm1"/>
  <origin xyz="0 0 0.4"/><axis xyz="0 0 1"/>
  <limit lower="-2.5" upper="2.5" effort="90" velocity="3"/></joint>
<joint name="elbow" type="revolute"><parent link="arm1"/><child link="arm2"/>
  <origin xyz="0.35 0 0.05"/><axis xyz="0 0 1"/>
  <limit lower="-2.5" upper="2.5" effort="40" velocity="3"/></joint>
<joint name="quill" type="prismatic"><parent link="arm2"/><child link="quill"/>
  <origin xyz="0.30 0 0" rpy="3.141592653589793 0 0"/><axis xyz="0 0 1"/>
  <limit lower="0" upper="0.25" effort="500" velocity="1"/></joint>
<joint name="roll" type="revolute"><parent link="quill"/><child link="flange"/>
  <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
  <limit lower="-6" upper="6" effort="8" velocity="6"/></joint>
<link name="tool"/>
<joint name="tool_joint" type="fixed"><parent link="flange"/><child link="tool"/>
  <origin xyz="0 0 0.05"/></joint>
</robot>
"""


def test_prismatic_urdf_arm_agrees_with_pinocchio_urdf_model(tmp_path: Path) -> None:
    """The URDF path, checked against pinocchio's own URDF model (not the reference builder)."""
    (tmp_path / "scara.urdf").write_text(SCARA_URDF)
    gear = 2 * np.pi / SCREW_LEAD
    joints = [{}, {}, {"gear_ratio": gear, "rotor_inertia": 2e-5, "motor_torque_bound": 0.8}, {}]
    data = {"name": "scara urdf", "urdf": "scara.urdf", "tip": "tool", "task": "vx,vy,vz,wz"}
    (tmp_path / "scara.yaml").write_text(yaml.safe_dump({**data, "joints": joints}))
    robot = load_robot(tmp_path / "scara.yaml")
    assert robot.joints[2].kind == "prismatic"
    assert robot.joints[2].limits == (0.0, 0.25)
    np.testing.assert_allclose(robot.torque_upper, [90.0, 40.0, gear * 0.8, 8.0], rtol=1e-15)
    urdf_model = pin.buildModelFromUrdf(str(tmp_path / "scara.urdf"))
    urdf_model.armature = np.array([0.0, 0.0, gear**2 * 2e-5, 0.0])
    agree_with_pinocchio(build_symbolic_model(robot), urdf_model, urdf_model.getFrameId("tool"))


@pytest.mark.parametrize("prismatic", [(1,), (0, 3, 5)])
def test_random_arm_with_prismatic_joints_agrees_with_pinocchio(prismatic: tuple[int, ...]):
    robot = random_arm(SEED + 11, dof=6, prismatic=prismatic)
    assert [i for i, j in enumerate(robot.joints) if j.is_prismatic] == list(prismatic)
    reference = build_pinocchio_model(robot)
    agree_with_pinocchio(build_symbolic_model(robot), reference.model, reference.tool_frame_id)


def test_compiled_path_of_a_prismatic_arm_agrees_with_pinocchio() -> None:
    """The batched C evaluation (operational terms) against the per-configuration pinocchio
    reference, and the compiled-code key tells a slide from a turn."""
    from dataclasses import replace

    from isodesign.dynamics.compiled import evaluate_operational, library_key
    from isodesign.reference.pinocchio_terms import operational_terms_pinocchio

    robot = random_arm(SEED + 12, dof=6, prismatic=(2,), lower_ratio=0.8)
    q = samples(robot.dof, SEED + 13)[0][:20]
    fast = evaluate_operational(robot, q)
    reference = operational_terms_pinocchio(robot, q)
    np.testing.assert_array_equal(fast.singular, reference.singular)
    for name in ("reflected", "gravity", "velocity_forms"):
        actual, expected = getattr(fast, name), getattr(reference, name)
        for k in np.flatnonzero(~reference.singular):
            scale = np.abs(expected[k]).max()
            assert np.abs(actual[k] - expected[k]).max() <= 1e-9 * scale
    turned = replace(robot, joints=tuple(replace(j, kind="revolute") for j in robot.joints))
    assert library_key(turned, "gcc") != library_key(robot, "gcc")
