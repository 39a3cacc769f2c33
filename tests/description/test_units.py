"""Robot-file values that look like degrees or millimetres warn with what was meant, and load."""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest
from description_support import two_link_robot, write_yaml

from isodesign.cli.app import main
from isodesign.description import load_robot
from isodesign.description.units import UnitWarning


def unit_warnings(path: Path) -> list[str]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        load_robot(path)
    return [str(w.message) for w in caught if issubclass(w.category, UnitWarning)]


def test_degrees_and_millimetres_warn_naming_file_key_and_meaning(tmp_path: Path) -> None:
    data = two_link_robot()
    data["joints"][0].update(alpha=-90, d=243.5, limits=[-160, 160])
    data["joints"][1].update(offset=90)
    path = write_yaml(tmp_path, data)
    messages = unit_warnings(path)
    assert messages == [
        f"{path}: joints.1.alpha: -90 rad is more than a full turn: it looks like degrees; "
        "write -90*deg (-1.5708 rad) if degrees were meant",
        f"{path}: joints.1.d: 243.5 m is longer than an arm: it looks like millimetres; "
        "write 0.2435 if millimetres were meant",
        f"{path}: joints.1.limits: [-160, 160] rad is more than a full turn: it looks like "
        "degrees; write [-160*deg, 160*deg] (-2.79253, 2.79253 rad) if degrees were meant",
        f"{path}: joints.2.offset: 90 rad is more than a full turn: it looks like degrees; "
        "write 90*deg (1.5708 rad) if degrees were meant",
    ]
    with pytest.warns(UnitWarning):  # the same four, seen above
        robot = load_robot(path)
    assert robot.joints[0].limits == (-160.0, 160.0)  # loaded as written


def test_si_values_and_full_turn_ranges_do_not_warn(tmp_path: Path) -> None:
    data = two_link_robot()
    data["joints"][0].update(alpha="-pi/2", d=2.5, limits=["-2*pi", "2*pi"])
    assert unit_warnings(write_yaml(tmp_path, data)) == []
    assert (
        unit_warnings(Path(__file__).resolve().parents[2] / "configs" / "robots" / "puma560.yaml")
        == []
    )


def test_prismatic_limits_are_lengths(tmp_path: Path) -> None:
    data = two_link_robot()
    data["joints"][1].update(type="prismatic", limits=[0, 400])
    path = write_yaml(tmp_path, data)
    (message,) = unit_warnings(path)
    assert message.startswith(f"{path}: joints.2.limits: [0, 400] m is longer than an arm")
    data["joints"][1].update(limits=[0.0, 7.0])  # 7 m of travel is not an angle
    assert unit_warnings(write_yaml(tmp_path, data)) == []


def test_validate_prints_the_unit_warning_and_passes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    data = two_link_robot()
    data["joints"][1].update(alpha=90)
    path = write_yaml(tmp_path, data)
    assert main(["validate", str(path)]) == 0
    captured = capsys.readouterr()
    assert captured.err.splitlines() == [
        f"warning: {path}: joints.2.alpha: 90 rad is more than a full turn: it looks like "
        "degrees; write 90*deg (1.5708 rad) if degrees were meant"
    ]
    assert "ok" in captured.out
