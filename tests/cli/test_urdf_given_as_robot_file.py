"""A URDF given where a YAML robot file is expected (``analyse``, ``validate``, a study's
``robot:``) is named as such, with the lines of the robot file to write instead of a
YAML syntax error; the robot file the message describes then loads."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
import yaml
from robot_support import ur5_urdf_path

from isodesign.cli.app import main

EXPECTED = (
    "ur5.urdf: this is a URDF (XML), not a YAML robot file; write a robot file beside it with "
    "the lines `name: ur5`, `urdf: ur5.urdf` and `tip: tool0` (the link the tool is on; this "
    "URDF's chains end at ee_link, base, tool0) and give that file instead"
)


@pytest.fixture
def urdf(tmp_path: Path) -> Path:
    return Path(shutil.copy(ur5_urdf_path(), tmp_path / "ur5.urdf"))


def _one_error(code: int, err: str) -> str:
    (line,) = [line for line in err.splitlines() if line.startswith("error: ")]
    assert code == 2 and "Traceback" not in err and "YAML" not in line.replace("YAML robot", "")
    return line


def test_analyse_a_urdf_says_how_to_write_the_robot_file(urdf, capsys):
    code = main(["analyse", str(urdf), "--q=0,0,0,0,0,0"])
    assert _one_error(code, capsys.readouterr().err) == f"error: {urdf.parent}/{EXPECTED}"


def test_validate_a_urdf_says_how_to_write_the_robot_file(urdf, capsys):
    code = main(["validate", str(urdf)])
    assert _one_error(code, capsys.readouterr().err) == f"error: {urdf.parent}/{EXPECTED}"


def test_a_study_naming_a_urdf_says_how_to_write_the_robot_file(urdf, tmp_path, capsys):
    study = {
        "name": "urdf_study",
        "robot": "ur5.urdf",
        "configurations": {"kind": "list", "values": [[0, -1, 1, 0, 1, 0]]},
        "output": {"plots": False},
    }
    (tmp_path / "study.yaml").write_text(yaml.safe_dump(study))
    code = main(["validate", str(tmp_path / "study.yaml")])
    assert EXPECTED in _one_error(code, capsys.readouterr().err)


def test_the_robot_file_the_message_describes_loads(urdf, tmp_path, capsys):
    (tmp_path / "robot.yaml").write_text("name: ur5\nurdf: ur5.urdf\ntip: tool0\n")
    assert main(["validate", str(tmp_path / "robot.yaml")]) == 0
    assert "robot.yaml: ok (robot 'ur5', 6 joints)" in capsys.readouterr().out
