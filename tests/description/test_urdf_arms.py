"""URDF arms as they come: grippers locked, frame names resolved, defaults stated once."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml
from description_support import random_configurations
from robot_support import PANDA_URDF_SUFFIX, Z1_URDF_SUFFIX, example_robot_urdf

from isodesign.description import load_robot
from isodesign.description.robot_file_schema import RobotFileNotice
from isodesign.errors import ConfigError
from isodesign.reference.pinocchio_model import build_pinocchio_model

DYNAMICS_TOLERANCE = 1e-10
PANDA_ARM = [f"panda_joint{i}" for i in range(1, 8)]
FINGERS = ["panda_finger_joint1", "panda_finger_joint2"]


def write_robot(directory: Path, urdf: Path, tip: str, **extra: object) -> Path:
    path = directory / "robot.yaml"
    data = {"name": "urdf arm", "urdf": str(urdf), "tip": tip, **extra}
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def load_with_notices(path: Path):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = load_robot(path)
    return robot, [str(w.message) for w in caught if issubclass(w.category, RobotFileNotice)]


def full_model_terms(urdf: Path, q_arm: np.ndarray, fingers: dict[str, float]):
    """Mass matrix and gravity of the arm joints in pinocchio's full URDF model, the other
    joints held at ``fingers`` (0 where not given): independent of the reduced model."""
    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    q = pin.neutral(model)
    arm = [model.joints[model.getJointId(name)].idx_v for name in PANDA_ARM]
    q[arm] = q_arm
    for name, value in fingers.items():
        q[model.joints[model.getJointId(name)].idx_q] = value
    mass = pin.crba(model, data, q)
    mass = np.triu(mass) + np.triu(mass, 1).T
    gravity = pin.computeGeneralizedGravity(model, data, q)
    return mass[np.ix_(arm, arm)], gravity[arm], pin.computeTotalMass(model)


@pytest.fixture(scope="module")
def panda() -> Path:
    return example_robot_urdf(PANDA_URDF_SUFFIX)


@pytest.mark.parametrize("locked", [{}, {"panda_finger_joint1": 0.03, "panda_finger_joint2": 0.01}])
def test_panda_fingers_are_locked_and_their_inertia_stays(tmp_path, panda, locked):
    extra = {"locked_joints": locked} if locked else {}
    robot, notices = load_with_notices(write_robot(tmp_path, panda, "panda_hand_tcp", **extra))
    assert [j.name for j in robot.joints] == PANDA_ARM
    locking = [n for n in notices if "their links' inertia stays" in n]
    assert len(locking) == 1
    for name in FINGERS:
        value = locked.get(name, 0.0)
        assert f"{name} = {value:g} m" in locking[0]
    reference = build_pinocchio_model(robot)
    for q in random_configurations(5, 7, seed=31):
        mass, gravity, total = full_model_terms(panda, q, locked)
        np.testing.assert_allclose(
            pin.crba(reference.model, reference.data, q), mass, atol=DYNAMICS_TOLERANCE
        )
        np.testing.assert_allclose(
            pin.computeGeneralizedGravity(reference.model, reference.data, q),
            gravity,
            atol=DYNAMICS_TOLERANCE,
        )
    assert sum(j.inertial.mass for j in robot.joints) == pytest.approx(total, rel=1e-12)


def test_a_joint_on_the_path_can_be_locked(tmp_path, panda):
    path = write_robot(tmp_path, panda, "panda_link8", locked_joints={"panda_joint7": "pi/4"})
    robot, notices = load_with_notices(path)
    assert [j.name for j in robot.joints] == PANDA_ARM[:6]
    assert "locked_joints: locked panda_joint7 = 0.785398 rad" in notices[0]


def test_unitree_z1_gripper_stator_is_one_place(tmp_path):
    """`gripperStator` names a link and the fixed joint that carries it: the same frame."""
    urdf = example_robot_urdf(Z1_URDF_SUFFIX)
    robot, notices = load_with_notices(write_robot(tmp_path, urdf, "gripperStator"))
    assert robot.dof == 6
    assert any("jointGripper = 0 rad" in n for n in notices)


AMBIGUOUS_URDF = """<robot name="arm"><link name="base"/>
<link name="link1"><inertial><mass value="1"/>
  <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
<link name="flange"/>
<joint name="j1" type="revolute"><parent link="base"/><child link="link1"/>
  <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="10" velocity="3"/></joint>
<joint name="link1" type="fixed"><parent link="link1"/><child link="flange"/>
  <origin xyz="0.3 0 0"/></joint>
</robot>"""


def test_a_name_of_frames_at_different_places_lists_the_candidates(tmp_path):
    (tmp_path / "arm.urdf").write_text(AMBIGUOUS_URDF)
    path = write_robot(tmp_path, tmp_path / "arm.urdf", "link1", task=["wz"])
    message = (
        "2 frames of the URDF are called 'link1', at different places "
        "(body frame on joint 'j1'; fixed_joint frame on joint 'j1'); "
        "name the link of the operational point"
    )
    with pytest.raises(ConfigError, match=re.escape(f"{path}: tip: {message}")):
        load_robot(path)
    assert load_robot(write_robot(tmp_path, tmp_path / "arm.urdf", "flange", task="wz")).dof == 1


def test_an_unknown_frame_lists_the_links(tmp_path, panda):
    with pytest.raises(ConfigError, match=r"tip: frame 'hand' not found .*panda_hand_tcp"):
        load_robot(write_robot(tmp_path, panda, "hand"))


@pytest.mark.parametrize(
    ("locked", "key", "message"),
    [
        ({"finger": 0.0}, "locked_joints.finger", "no joint 'finger' in the URDF"),
        ({name: 0.0 for name in PANDA_ARM}, "locked_joints", "every joint on the path"),
        ({"panda_joint1": "ten"}, "locked_joints.panda_joint1", "cannot read"),
    ],
)
def test_bad_locked_joints_name_the_key(tmp_path, panda, locked, key, message):
    path = write_robot(tmp_path, panda, "panda_link8", locked_joints=locked)
    with pytest.raises(ConfigError, match=re.escape(f"{path}: {key}: ") + ".*" + message):
        load_robot(path)


def test_locked_joints_need_a_urdf(tmp_path):
    from description_support import two_link_robot, write_yaml

    path = write_yaml(tmp_path, {**two_link_robot(), "locked_joints": {"joint1": 0.0}})
    with pytest.raises(ConfigError, match="locked_joints: is only used with urdf"):
        load_robot(path)


def test_urdf_defaults_are_stated_in_one_notice(tmp_path, panda):
    _, notices = load_with_notices(write_robot(tmp_path, panda, "panda_link8"))
    defaults = [n for n in notices if "rotor inertia" in n]
    assert len(defaults) == 1
    assert "joints: not given" in defaults[0]
    assert "rotor inertia is taken as zero" in defaults[0]
    assert "URDF effort limits" in defaults[0]
    stated = write_robot(
        tmp_path, panda, "panda_link8", joints=[{"rotor_inertia": 1e-4} for _ in PANDA_ARM]
    )
    _, notices = load_with_notices(stated)
    assert not [n for n in notices if "rotor inertia" in n]


def test_urdf_values_that_look_like_degrees_or_millimetres_warn(tmp_path, panda):
    from isodesign.description.units import UnitWarning

    path = write_robot(
        tmp_path, panda, "panda_link8", locked_joints={"panda_joint7": 45}, tool=[0, 0, 103.4]
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        load_robot(path)
    messages = [str(w.message) for w in caught if issubclass(w.category, UnitWarning)]
    assert messages == [
        f"{path}: locked_joints.panda_joint7: 45 rad is more than a full turn: it looks like "
        "degrees; write 45*deg (0.785398 rad) if degrees were meant",
        f"{path}: tool: [0, 0, 103.4] m is longer than an arm: it looks like millimetres; "
        "write [0, 0, 0.1034] if millimetres were meant",
    ]
