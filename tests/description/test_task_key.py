"""The ``task:`` key: robot-file default, study and variant overrides, ``analyse --task``."""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest
import yaml
from description_support import two_link_robot, write_yaml

from isodesign.cli.app import main
from isodesign.description import RobotDescription, load_robot
from isodesign.description.task import Task
from isodesign.dynamics.layout import structure_key
from isodesign.errors import ConfigError
from isodesign.study.study_file_reader import load_study

pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality")


def four_joint_file(tmp_path: Path, task: object = None) -> Path:
    data = two_link_robot()
    data["joints"] = data["joints"] * 2
    del data["task"]
    if task is not None:
        data["task"] = task
    return write_yaml(tmp_path, data)


def test_six_joint_arm_defaults_to_all_six_components():
    robot = load_robot("puma560")
    assert robot.task == Task()
    assert robot.task.components == ("vx", "vy", "vz", "wx", "wy", "wz")


def test_file_task_is_read_in_jacobian_row_order(tmp_path: Path):
    robot = load_robot(four_joint_file(tmp_path, ["wz", "vx", "vy", "vz"]))
    assert robot.task.components == ("vx", "vy", "vz", "wz")
    assert robot.task.rows == (0, 1, 2, 5)
    assert load_robot(four_joint_file(tmp_path, "vx, vz")).task.components == ("vx", "vz")


def test_builtin_planar_arm_states_its_planar_task():
    assert str(load_robot("planar3").task) == "vx,vy,wz"


def test_short_arm_without_task_names_the_key_and_suggests_one(tmp_path: Path):
    path = four_joint_file(tmp_path)
    with pytest.raises(ConfigError, match=r"robot\.yaml: task: an arm of 4 joints .*vx,vy,vz,wz"):
        load_robot(path)


@pytest.mark.parametrize(
    ("task", "message"),
    [
        (["vx", "vy", "vz", "wx", "wz"], "task vx,vy,vz,wx,wz has 5 components but the arm has 4"),
        (["vx", "vq"], "unknown component"),
        (["vx", "vx"], "repeated component"),
        ([], "at least one"),
        (3, "must be a list of twist components"),
    ],
)
def test_bad_file_task_is_one_clear_error(tmp_path: Path, task: object, message: str):
    path = four_joint_file(tmp_path, task)
    with pytest.raises(ConfigError, match=message) as info:
        load_robot(path)
    assert info.value.key == "task"
    assert info.value.file == str(path)


def test_override_replaces_the_file_task(tmp_path: Path):
    path = four_joint_file(tmp_path, ["vx", "vy", "vz", "wz"])
    assert load_robot(path, task="vx,vy,vz").task.components == ("vx", "vy", "vz")
    # an override makes a missing file task acceptable
    assert load_robot(four_joint_file(tmp_path), task=Task(("vx", "vy"))).task.dimension == 2


def test_task_changes_neither_the_fingerprint_nor_the_compiled_model_key():
    robot = load_robot("puma560")
    position = robot.with_task(Task(("vx", "vy", "vz")))
    assert position.fingerprint() == robot.fingerprint()
    assert structure_key(position) == structure_key(robot)


def test_task_survives_the_plain_data_round_trip():
    robot = load_robot("puma560").with_task(Task(("vx", "vy", "vz", "wz")))
    back = RobotDescription.from_dict(robot.to_dict())
    assert back.task == robot.task
    assert back.fingerprint() == robot.fingerprint()


def study_file(tmp_path: Path, **top: object) -> Path:
    data = {
        "name": "tasks",
        "robot": "puma560",
        "configurations": {"kind": "list", "values": [[0.1, 0.2, 0.3, 0.4, 0.5, 0.6]]},
        "variants": {
            "full": [1, 1, 1, 1, 1, 1],
            "position": {"task": ["vx", "vy", "vz"]},
        },
        **top,
    }
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_study_and_variant_tasks_override_the_robot_file(tmp_path: Path):
    study = load_study(study_file(tmp_path, task="vx,vy,vz,wz"))
    assert str(study.robot.task) == "vx,vy,vz,wz"
    assert str(study.variant_robot("full").task) == "vx,vy,vz,wz"
    assert str(study.variant_robot("position").task) == "vx,vy,vz"
    assert study.variant_robot("position").fingerprint() == study.robot.fingerprint()
    assert study.normalised["variants"]["position"]["task"] == "vx,vy,vz"
    other = load_study(study_file(tmp_path, task="vx,vy,vz,wx"))
    assert other.study_hash != study.study_hash
    assert str(load_study(study_file(tmp_path)).robot.task) == "vx,vy,vz,wx,wy,wz"


@pytest.mark.parametrize(
    ("top", "variant_task", "key", "message"),
    [
        ({}, ["vx", "vq"], "variants.position.task", "unknown component"),
        ({}, "vx,vx", "variants.position.task", "repeated component"),
        ({"task": ["vx", "wq"]}, ["vx"], "task", "unknown component"),
        ({"task": 1.5}, ["vx"], "task", "must be a list of twist components"),
    ],
)
def test_bad_study_tasks_name_the_key(
    tmp_path: Path, top: dict[str, object], variant_task: object, key: str, message: str
):
    path = study_file(tmp_path, **top)
    data = yaml.safe_load(path.read_text())
    data["variants"]["position"]["task"] = variant_task
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match=message) as info:
        load_study(path)
    assert info.value.key == key
    assert info.value.file == str(path)


def test_analyse_task_option_errors_name_the_option(capsys: pytest.CaptureFixture[str]):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert main(["analyse", "puma560", "--q=0,1,1,0,1,0", "--task", "vx,vq"]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert err == ["error: --task: unknown component(s) vq; choose from vx, vy, vz, wx, wy, wz"]
        assert main(["analyse", "planar3", "--q=0,1,1", "--task", "vx,vy,vz,wz"]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert err == [
            "error: --task: task vx,vy,vz,wz has 4 components but the arm has 3 joints: "
            "name at most 3"
        ]
