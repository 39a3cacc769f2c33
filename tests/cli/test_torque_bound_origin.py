"""Torque bounds an analysis cannot use are reported where they came from: the robot file's
key when the file states them, the sizing when it computed them."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from isodesign.cli.app import main

REPO = Path(__file__).resolve().parents[2]
PANDA_STUDY = {
    "name": "panda_ready",
    "robot": "panda",
    "configurations": {"kind": "list", "units": "deg", "values": [[0, 0, 0, -90, 0, 90, 45]]},
    "sizing": {"requirements": {"a_iso": 1.0}},
    "output": {"plots": False},
}


def _error_line(err: str) -> str:
    (line,) = [line for line in err.splitlines() if line.startswith("error: ")]
    assert "Traceback" not in err
    return line


@pytest.fixture
def overflowing_robot(tmp_path: Path) -> Path:
    """planar3 with joint 2's motor-side bound times its gear ratio beyond a float."""
    data = yaml.safe_load((REPO / "configs" / "robots" / "planar3.yaml").read_text())
    data["joints"][1].update(gear_ratio=1e3, motor_torque_bound=1e306)
    path = tmp_path / "robot.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize("command", [["analyse", "--q=0,0.5,0.5"], ["validate"]])
def test_bounds_from_a_file_name_the_file_and_the_joint(overflowing_robot, command, capsys):
    code = main([command[0], str(overflowing_robot), *command[1:]])
    assert code == 2
    assert _error_line(capsys.readouterr().err) == (
        f"error: {overflowing_robot}: joints.2: the joint-side torque bound [-inf, inf] N*m is "
        "not finite (|gear_ratio| times the stated bound overflows)"
    )


@pytest.mark.parametrize("command", [["analyse", "--q=0,0.5,0.5"], ["validate"]])
def test_a_bound_too_narrow_to_divide_by_names_the_file_and_the_joint(tmp_path, command, capsys):
    """planar3's joint 2 at 1e-300 N*m motor-side (1e-298 N*m joint side, ratio 100): its
    normalised gravity torque, about 1e298 times, would overflow; 1e-99 still analyses."""
    data = yaml.safe_load((REPO / "configs" / "robots" / "planar3.yaml").read_text())
    data["joints"][1]["motor_torque_bound"] = 1e-300
    path = tmp_path / "robot.yaml"
    path.write_text(yaml.safe_dump(data))
    assert main([command[0], str(path), *command[1:]]) == 2
    assert _error_line(capsys.readouterr().err) == (
        f"error: {path}: joints.2: the joint-side torque bound [-1e-298, 1e-298] N*m is narrower "
        "than 1e-100 N*m: no drive gives so little, and the analysis divides by it"
    )
    data["joints"][1]["motor_torque_bound"] = 1e-99
    path.write_text(yaml.safe_dump(data))
    assert main([command[0], str(path), *command[1:]]) == 0


def test_a_zero_bound_from_the_sizing_says_the_sizing_gave_it(tmp_path, capsys):
    """The minimum-cost design of the Panda at this pose asks no torque of joint 1 (the other
    six joints meet a_iso = 1 m/s^2): a zero-width bound the re-analysis cannot use."""
    study = tmp_path / "study.yaml"
    study.write_text(yaml.safe_dump(PANDA_STUDY))
    code = main(["run", str(study), "--out", str(tmp_path / "out")])
    line = _error_line(capsys.readouterr().err)
    assert code == 2
    assert line.startswith("error: sizing: the convex sizing gave joint 1 a torque bound of ")
    assert line.endswith(
        "N*m (zero within solver round-off): the requirements need no torque of joint 1 at "
        "these configurations, and a zero-width bound cannot be analysed; give joint 1 a "
        "positive sizing.lower_bounds entry"
    )
    # the remedy named works
    PANDA_STUDY["sizing"]["lower_bounds"] = [1.0, None, None, None, None, None, None]
    study.write_text(yaml.safe_dump(PANDA_STUDY))
    assert main(["run", str(study), "--out", str(tmp_path / "fixed")]) == 0, capsys.readouterr()
