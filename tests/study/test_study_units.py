"""Degree-looking joint values where radians are read: the study and ``analyse`` warn, saying
what was probably meant; the terminal summary counts what was not analysed; a requirement
with nothing to check says why."""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest
from robot_support import random_arm
from study_support import GRID_STUDY, LIST_STUDY, write_study

from isodesign.cli.app import main
from isodesign.description.units import UnitWarning, degrees_hint, joints_beyond_a_turn
from isodesign.study.study_file_reader import load_study

pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality")

DEGREES = [[0, 33, -24, 0, 87, 0], [0, 33, 90, 0, 5.43, 0]]


def _unit_warnings(path) -> list[str]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        load_study(path)
    return [str(w.message) for w in caught if issubclass(w.category, UnitWarning)]


def test_a_list_in_degrees_without_units_warns_with_the_fix(tmp_path):
    configurations = {"kind": "list", "values": DEGREES}
    path = write_study(tmp_path, LIST_STUDY, configurations=configurations)
    assert _unit_warnings(path) == [
        f"{path}: configurations.units: rad (the default); q2, q3, q5 reach up to 90 rad, more "
        "than a full turn: the values look like degrees; write `units: deg` under "
        "configurations if they are"
    ]
    stated = write_study(tmp_path, LIST_STUDY, configurations={**configurations, "units": "deg"})
    assert _unit_warnings(stated) == []


def test_a_grid_in_degrees_without_units_warns(tmp_path):
    configurations = {**GRID_STUDY["configurations"]}
    configurations.pop("units")
    path = write_study(tmp_path, GRID_STUDY, configurations=configurations)
    (message,) = _unit_warnings(path)
    assert "configurations.units: rad (the default); q2, q3, q5 reach up to 180 rad" in message
    assert _unit_warnings(write_study(tmp_path, GRID_STUDY)) == []  # units: deg


def test_radians_within_a_turn_and_prismatic_travel_do_not_warn():
    arm = random_arm(dof=6, prismatic=(2,))  # joint 3 slides
    q = np.zeros((2, 6))
    q[0, :] = 2 * np.pi  # a full turn is a real radian value
    assert joints_beyond_a_turn(arm, q) == []
    q[1, 2] = 7.0  # joint 3 slides 7 m: metres, not degrees
    assert joints_beyond_a_turn(arm, q) == []
    q[1, 1] = -7.0
    assert joints_beyond_a_turn(arm, q) == [2]
    assert degrees_hint(arm, q, "do X") == (
        "q2 reach up to 7 rad, more than a full turn: the values look like degrees; do X if they are"
    )


def test_analyse_without_deg_on_degree_values_warns_first(capsys):
    assert main(["analyse", "puma560", "--q=0,33,-24,0,87,0"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert err[0] == (
        "warning: --q: q2, q3, q5 reach up to 87 rad, more than a full turn: the values look "
        "like degrees; pass --deg if they are"
    )
    assert main(["analyse", "puma560", "--q=0,33,-24,0,87,0", "--deg"]) == 0
    assert "look like degrees" not in capsys.readouterr().err


def test_summary_counts_what_was_not_analysed_and_unchecked_requirements_say_why(tmp_path, capsys):
    study = write_study(
        tmp_path,
        LIST_STUDY,
        configurations={"kind": "list", "values": DEGREES},
        requirements={"a_iso": {"min": 1.0}},
    )
    assert main(["run", str(study), "--out", str(tmp_path / "out")]) == 1
    captured = capsys.readouterr()
    assert "2 of 2 configurations outside the robot file's joint limits (not analysed)" in (
        captured.out
    )
    assert re.search(
        r"^requirement a_iso >= 1 m/s\^2 not met: no configuration was checked "
        r"\(2 outside the joint limits\)$",
        captured.err,
        re.MULTILINE,
    )
    assert "violated at 0 of 0" not in captured.err


def test_summary_counts_singular_configurations(tmp_path, capsys):
    # LIST_STUDY's third configuration has q5 = 0: the wrist is singular
    study = write_study(
        tmp_path, LIST_STUDY, requirements={"a_iso": {"min": 0.1}, "singular": "ignore"}
    )
    assert main(["run", str(study), "--out", str(tmp_path / "out")]) == 0
    out = capsys.readouterr().out
    assert "1 of 3 configurations singular (values left empty)" in out
    assert "outside the robot file's joint limits" not in out


def test_a_tool_in_millimetres_warns_in_the_study_and_in_analyse(tmp_path, capsys):
    variants = {"base": [1] * 6, "far": {"tool": [0, 0, 152.4]}}
    path = write_study(tmp_path, LIST_STUDY, tool=[0, 0, 100], variants=variants)
    assert _unit_warnings(path) == [
        f"{path}: tool: [0, 0, 100] m is longer than an arm: it looks like millimetres; "
        "write [0, 0, 0.1] if millimetres were meant",
        f"{path}: variants.far.tool: [0, 0, 152.4] m is longer than an arm: it looks like "
        "millimetres; write [0, 0, 0.1524] if millimetres were meant",
    ]
    metres = write_study(tmp_path, LIST_STUDY, tool=[0, 0, 0.1], variants={"base": [1] * 6})
    assert _unit_warnings(metres) == []
    q = "--q=0,0.5,-0.4,0,1.5,0"
    assert main(["analyse", "puma560", q, "--tool", "0,0,152.4"]) == 0
    assert (
        "warning: --tool: [0, 0, 152.4] m is longer than an arm: it looks like millimetres; "
        "write [0, 0, 0.1524] if millimetres were meant" in capsys.readouterr().err.splitlines()
    )
    assert main(["analyse", "puma560", q, "--tool", "0,0,0.1524"]) == 0
    assert "millimetres" not in capsys.readouterr().err
