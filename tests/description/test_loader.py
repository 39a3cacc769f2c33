"""load_robot / validate_robot_file: the built-in PUMA 560 and every validation rule."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml
from description_support import two_link_robot, write_yaml

from isodesign.description import (
    InertiaWarning,
    Payload,
    builtin_robot_names,
    load_robot,
    validate_robot_file,
)
from isodesign.description.builtin import builtin_robot_dir
from isodesign.errors import ConfigError
from isodesign.reference.pinocchio_model import build_pinocchio_model

EXACT = 1e-12
AKB_GEAR_RATIOS = np.array([-62.61, 107.8, -53.71, 76.04, 71.92, 76.69])
AKB_INERTIA_AT_JOINT = np.array([1.14, 4.71, 0.83, 0.200, 0.179, 0.193])
BK95_MOTOR_BOUNDS = np.array([1.45, 1.70, 1.62, 0.30, 0.27, 0.26])


def load_puma():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", InertiaWarning)
        return load_robot("puma560")


def expect_error(path: Path, key: str | None, match: str) -> None:
    where = f"{path}: {key}: " if key else f"{path}: "
    with pytest.raises(ConfigError, match=re.escape(where) + ".*" + match) as info:
        load_robot(path)
    assert info.value.key == key
    assert info.value.file == str(path)


# --- the built-in PUMA 560 ------------------------------------------------------------------


def test_builtin_names_list_the_shipped_files():
    names = builtin_robot_names()
    assert "puma560" in names
    assert names == sorted(p.stem for p in builtin_robot_dir().glob("*.yaml"))


def test_puma560_loads_with_akb_drives_and_paper_bounds():
    robot = load_puma()
    assert robot.dof == 6
    assert robot.source == builtin_robot_dir() / "puma560.yaml"
    np.testing.assert_allclose(robot.gear_ratios, AKB_GEAR_RATIOS, rtol=0, atol=EXACT)
    np.testing.assert_allclose(
        robot.torque_upper, np.abs(AKB_GEAR_RATIOS) * BK95_MOTOR_BOUNDS, rtol=EXACT
    )
    np.testing.assert_allclose(robot.torque_lower, -robot.torque_upper, rtol=EXACT)
    reflected = np.array([j.actuator.reflected_inertia for j in robot.joints])
    np.testing.assert_allclose(reflected, AKB_INERTIA_AT_JOINT, rtol=0, atol=EXACT)
    np.testing.assert_allclose(robot.gravity, [0.0, 0.0, -9.81])
    assert all(np.all(np.isfinite(j.limits)) and j.limits[0] < j.limits[1] for j in robot.joints)


def test_puma560_link3_inertia_is_reported_by_validate_and_loads_unchanged():
    path = builtin_robot_dir() / "puma560.yaml"
    with pytest.warns(InertiaWarning, match=re.escape(f"{path}: joints.3.inertia") + ".*elbow"):
        robot = validate_robot_file("puma560")
    np.testing.assert_array_equal(robot.joints[2].inertial.inertia, np.diag([0.066, 0.0125, 0.086]))


def test_puma560_known_data_is_reported_once_by_validate_and_never_on_load():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        load_robot("puma560")
    assert not caught
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        validate_robot_file("puma560")
    assert [str(w.message).split(": ")[1] for w in caught] == ["joints.3.inertia"]
    assert "triangle inequality" in (builtin_robot_dir() / "puma560.yaml").read_text()


def test_a_user_file_with_the_same_inertia_warns_on_load(tmp_path):
    data = yaml.safe_load((builtin_robot_dir() / "puma560.yaml").read_text())
    path = write_yaml(tmp_path, data)
    with pytest.warns(InertiaWarning, match=re.escape(f"{path}: joints.3.inertia")):
        load_robot(path)


def test_puma560_wrist_point_at_ready_pose_matches_hand_computation():
    """Ready pose q = (0, -pi/2, pi/2, 0, 0, 0): the forearm points up, the wrist point is at
    x = a_3, y = d_2 + d_3, z = a_2 + d_4 (AKB modified DH)."""
    robot = load_puma()
    reference = build_pinocchio_model(robot)
    pin.framesForwardKinematics(
        reference.model, reference.data, np.array([0.0, -np.pi / 2, np.pi / 2, 0.0, 0.0, 0.0])
    )
    position = reference.data.oMf[reference.tool_frame_id].translation
    np.testing.assert_allclose(position, [-0.0203, 0.2435 - 0.0934, 0.4318 + 0.4331], atol=EXACT)


def test_puma560_link1_mass_acts_on_nothing():
    """The file says link 1's unmeasured mass is irrelevant: a nominal 10 kg leaves A and g equal."""
    robot = load_puma()
    from dataclasses import replace

    heavy_link1 = replace(robot.joints[0].inertial, mass=10.0)
    heavy = replace(
        robot, joints=(replace(robot.joints[0], inertial=heavy_link1), *robot.joints[1:])
    )
    q = np.random.default_rng(3).uniform(-np.pi, np.pi, 6)
    light_ref, heavy_ref = build_pinocchio_model(robot), build_pinocchio_model(heavy)
    np.testing.assert_allclose(
        pin.crba(heavy_ref.model, heavy_ref.data, q),
        pin.crba(light_ref.model, light_ref.data, q),
        atol=EXACT,
    )
    np.testing.assert_allclose(
        pin.computeGeneralizedGravity(heavy_ref.model, heavy_ref.data, q),
        pin.computeGeneralizedGravity(light_ref.model, light_ref.data, q),
        atol=EXACT,
    )


def test_overrides_replace_tool_gravity_and_payload():
    robot = load_robot("planar3", tool=[0.1, 0.0, 0.0], gravity=[0.0, 0.0, -9.81], payload=2.0)
    np.testing.assert_array_equal(robot.tool, [0.1, 0.0, 0.0])
    np.testing.assert_array_equal(robot.gravity, [0.0, 0.0, -9.81])
    assert robot.payload is not None and robot.payload.mass == 2.0
    body = Payload(1.0, np.eye(3) * 1e-3)
    assert load_robot("planar3", payload=body).payload is body


def test_bad_overrides_are_config_errors():
    with pytest.raises(ConfigError, match=r"tool: expected 3 finite numbers"):
        load_robot("planar3", tool=[0.1, 0.0])
    with pytest.raises(ConfigError, match=r"payload: payload mass must be >= 0"):
        load_robot("planar3", payload=-1.0)


def test_validate_robot_file_returns_the_robot(tmp_path):
    path = write_yaml(tmp_path, two_link_robot())
    robot = validate_robot_file(path)
    assert robot.dof == 2
    assert [j.name for j in robot.joints] == ["joint1", "joint2"]


def test_defaults_and_expressions(tmp_path):
    data = two_link_robot()
    for key in ("gear_ratio", "rotor_inertia"):
        del data["joints"][0][key]
    data["joints"][1]["offset"] = "90*deg"
    data["joints"][1]["joint_torque_bound"] = [-3.0, 4.0]
    del data["joints"][1]["motor_torque_bound"]
    robot = load_robot(write_yaml(tmp_path, data))
    first, second = robot.joints
    assert first.actuator.gear_ratio == 1.0 and first.actuator.rotor_inertia == 0.0
    assert first.limits is None and first.actuator.motor_speed_max is None
    assert (second.actuator.torque_lower, second.actuator.torque_upper) == (-3.0, 4.0)
    np.testing.assert_allclose(robot.tool, 0.0)
    np.testing.assert_allclose(robot.gravity, [0.0, 0.0, -9.81])


def test_zero_mass_is_a_massless_link(tmp_path):
    data = two_link_robot()
    data["joints"][1]["mass"] = 0.0
    assert load_robot(write_yaml(tmp_path, data)).joints[1].inertial.mass == 0.0


def test_consistent_inertias_give_no_warning(tmp_path):
    path = write_yaml(tmp_path, two_link_robot())
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        load_robot(path)
        load_robot("planar3")


def test_full_3x3_inertia_equals_six_numbers(tmp_path):
    six = two_link_robot()
    six["joints"][0]["inertia"] = [0.03, 0.02, 0.02, 0.001, -0.002, 0.003]
    full = two_link_robot()
    full["joints"][0]["inertia"] = [
        [0.03, 0.001, -0.002],
        [0.001, 0.02, 0.003],
        [-0.002, 0.003, 0.02],
    ]
    a = load_robot(write_yaml(tmp_path, six, "six.yaml")).joints[0].inertial.inertia
    b = load_robot(write_yaml(tmp_path, full, "full.yaml")).joints[0].inertial.inertia
    np.testing.assert_array_equal(a, b)


# --- validation rules: FILE: key.path: what is wrong ---------------------------------------


def _mutate(data, key_path, value):
    """Set (or with value None: delete) the dotted key path (list entries counted from 1)."""
    *parents, last = key_path.split(".")
    node = data
    for part in parents:
        node = node[int(part) - 1] if part.isdigit() else node[part]
    index = int(last) - 1 if last.isdigit() else last
    if value is None:
        del node[index]
    else:
        node[index] = value


INVALID_CASES = [
    # (id, key path to change, new value (None: delete), reported key, message pattern)
    ("missing joint key", "joints.2.mass", None, "joints.2.mass", "missing required key"),
    ("missing name", "name", None, "name", "missing required key"),
    ("missing dh row key", "joints.1.alpha", None, "joints.1.alpha", "missing required key"),
    ("unknown joint key", "joints.1.masss", 1.0, "joints.1.masss", "unknown key"),
    ("unknown top key", "gravty", [0, 0, -9.81], "gravty", "unknown key"),
    ("com length", "joints.1.com", [0.0, 0.0], "joints.1.com", "expected 3 numbers, got 2"),
    ("gravity length", "gravity", [0.0, -9.81], "gravity", "expected 3 numbers, got 2"),
    ("tool length", "tool", [0.0, 0.0, 0.0, 1.0], "tool", "expected 3 numbers, got 4"),
    ("limits length", "joints.2.limits", [-1.0, 0.0, 1.0], "joints.2.limits", "expected 2 numbers"),
    (
        "inertia length",
        "joints.1.inertia",
        [1.0, 1.0, 1.0, 0.0],
        "joints.1.inertia",
        "expected a 3x3 list or 6",
    ),
    ("negative mass", "joints.2.mass", -0.5, "joints.2.mass", "must be >= 0"),
    ("negative rotor", "joints.1.rotor_inertia", -1e-6, "joints.1.rotor_inertia", "must be >= 0"),
    (
        "zero bound",
        "joints.1.motor_torque_bound",
        0.0,
        "joints.1.motor_torque_bound",
        "must be > 0",
    ),
    (
        "negative bound",
        "joints.2.motor_torque_bound",
        -1.0,
        "joints.2.motor_torque_bound",
        "must be > 0",
    ),
    (
        "bound not below",
        "joints.2.motor_torque_bound",
        [2.0, -2.0],
        "joints.2.motor_torque_bound",
        "lower 2 must be below upper -2",
    ),
    (
        "bound without zero",
        "joints.2.motor_torque_bound",
        [0.5, 2.0],
        "joints.2.motor_torque_bound",
        r"\[lower, upper\] = \[0.5, 2\] must have lower < 0 < upper",
    ),
    (
        "limits not below",
        "joints.2.limits",
        [1.0, -1.0],
        "joints.2.limits",
        "lower 1 must be below upper -1",
    ),
    (
        "speed not positive",
        "joints.1.motor_speed_max",
        0.0,
        "joints.1.motor_speed_max",
        "must be > 0",
    ),
    (
        "asymmetric inertia",
        "joints.1.inertia",
        [[1, 0.1, 0], [0, 1, 0], [0, 0, 1]],
        "joints.1.inertia",
        "not symmetric",
    ),
    (
        "negative moment",
        "joints.2.inertia",
        [0.01, 0.01, -0.001, 0, 0, 0],
        "joints.2.inertia",
        "negative eigenvalue",
    ),
    (
        "indefinite products",
        "joints.2.inertia",
        [0.01, 0.01, 0.01, 0.02, 0, 0],
        "joints.2.inertia",
        "negative eigenvalue",
    ),
    ("zero gear ratio", "joints.1.gear_ratio", 0.0, "joints.1.gear_ratio", "must not be zero"),
    (
        "both bounds",
        "joints.2.joint_torque_bound",
        10.0,
        "joints.2",
        "exactly one of motor_torque_bound and joint_torque_bound, not both",
    ),
    (
        "neither bound",
        "joints.1.motor_torque_bound",
        None,
        "joints.1",
        "exactly one of motor_torque_bound and joint_torque_bound",
    ),
    ("bad dh", "dh", "craig", "dh", "Input should be 'standard' or 'modified'"),
    ("not a number", "joints.1.d", "ten", "joints.1.d", "cannot read 'ten' as a number"),
    ("unsafe expression", "joints.1.d", "__import__('os')", "joints.1.d", "only numbers, pi, deg"),
    ("boolean", "joints.1.mass", True, "joints.1.mass", "expected a number"),
    ("infinite", "joints.1.a", float("inf"), "joints.1.a", "expected a finite number"),
    ("joint not a mapping", "joints.2", 3.0, "joints.2", "valid dictionary"),
    ("no kinematics", "dh", None, "dh", "missing kinematics"),
    ("tip with dh", "tip", "tool0", "tip", "tip: is only used with urdf:"),
    ("dh and urdf", "urdf", "arm.urdf", "urdf", "either dh: or urdf:, not both"),
    ("empty joints", "joints", [], "joints", "non-empty list of joints"),
]


@pytest.mark.parametrize(
    ("change", "value", "key", "match"),
    [c[1:] for c in INVALID_CASES],
    ids=[c[0] for c in INVALID_CASES],
)
def test_invalid_robot_file_names_file_and_key(tmp_path, change, value, key, match):
    data = two_link_robot()
    _mutate(data, change, value)
    expect_error(write_yaml(tmp_path, data), key, match)


def test_yaml_syntax_error_names_file_and_line(tmp_path):
    path = tmp_path / "broken.yaml"
    path.write_text("name: x\ndh: modified\njoints: [\n  {a: 1\n")
    expect_error(path, None, r"YAML syntax error at line \d+")


def test_repeated_key_is_an_error(tmp_path):
    path = tmp_path / "twice.yaml"
    path.write_text("name: x\nname: y\ndh: modified\njoints: []\n")
    expect_error(path, None, r"YAML syntax error at line 2, column 1: duplicate key 'name'")


def test_unknown_key_lists_the_valid_keys(tmp_path):
    data = two_link_robot()
    data["joints"][0]["gear"] = 10.0
    expect_error(
        write_yaml(tmp_path, data), "joints.1.gear", r"unknown key \(valid keys here: .*gear_ratio"
    )


def test_empty_file(tmp_path):
    path = tmp_path / "empty.yaml"
    path.write_text("# nothing here\n")
    expect_error(path, None, "the robot file is empty")


def test_top_level_not_a_mapping(tmp_path):
    path = tmp_path / "list.yaml"
    path.write_text("- a\n- b\n")
    expect_error(path, None, "expected a mapping")


def test_file_not_found_lists_builtin_names(tmp_path):
    missing = tmp_path / "nope.yaml"
    with pytest.raises(
        ConfigError, match=re.escape(f"{missing}: robot file not found") + ".*puma560"
    ):
        load_robot(missing)
    with pytest.raises(
        ConfigError, match=r"^puma5600: robot file not found.*built-in robots: .*puma560"
    ):
        load_robot("puma5600")


def test_first_error_reports_how_many_more(tmp_path):
    data = two_link_robot()
    data["joints"][0]["mass"] = -1.0
    data["joints"][0]["gear_ratio"] = 0.0
    expect_error(write_yaml(tmp_path, data), "joints.1.mass", r"must be >= 0.*\(and 1 more problem")


def test_yaml_style_exponent_without_dot_is_a_number(tmp_path):
    """PyYAML reads ``1e-5`` (no dot) as a string; it must still be accepted as 1e-5."""
    path = tmp_path / "exp.yaml"
    text = write_yaml(tmp_path, two_link_robot()).read_text().replace("1.0e-05", "1e-5")
    assert "1e-5" in text
    path.write_text(text)
    assert load_robot(path).joints[0].actuator.rotor_inertia == 1e-5
