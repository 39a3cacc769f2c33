"""Results no real arm would give are flagged where they are read (terminal and report.md):
drives without rotor inertia (a_iso, b_iso of massless rotors) and sized torque bounds beyond
any drive made."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import yaml

from isodesign.cli.app import main
from isodesign.description import load_robot

REPO = Path(__file__).resolve().parents[2]
PUMA = {
    "name": "puma_point",
    "robot": "puma560",
    "tool": [0, 0, 0.1524],
    "configurations": {"kind": "list", "units": "deg", "values": [[0, 33, -24, 0, 87, 0]]},
    "output": {"plots": False},
}
PANDA = {
    "name": "panda_point",
    "robot": "panda",
    "configurations": {"kind": "list", "units": "deg", "values": [[0, 0, 0, -90, 0, 90, 45]]},
    "output": {"plots": False},
}
NO_ROTORS = "no joint of the robot states a rotor inertia"


def _run(tmp_path: Path, study: dict, capsys) -> tuple[int, str, str]:
    (tmp_path / "study.yaml").write_text(yaml.safe_dump(study))
    code = main(["run", str(tmp_path / "study.yaml"), "--out", str(tmp_path / "out")])
    captured = capsys.readouterr()
    return code, captured.err, (tmp_path / "out" / "report.md").read_text()


def test_an_arm_without_rotor_inertias_is_flagged_in_terminal_and_report(tmp_path, capsys):
    assert not load_robot("panda").rotor_inertias.any()  # the case in question
    code, err, report = _run(tmp_path, PANDA, capsys)
    assert code == 0
    (line,) = [line for line in err.splitlines() if NO_ROTORS in line]
    assert line == (
        "warning: variant base: no joint of the robot states a rotor inertia (rotor_inertia 0), "
        "so a_iso and b_iso leave out the drives' reflected inertia G^2 J_m: values of massless "
        "rotors, an upper bound that real geared drives lower"
    )
    assert f"- {line.removeprefix('warning: ')}" in report


def test_an_arm_with_rotor_inertias_is_not_flagged(tmp_path, capsys):
    assert load_robot("puma560").rotor_inertias.all()
    code, err, report = _run(tmp_path, PUMA, capsys)
    assert code == 0 and NO_ROTORS not in err + report and "## Plausibility" not in report


def test_a_sized_bound_beyond_any_drive_is_flagged(tmp_path, capsys):
    from isodesign.sizing.outcome.bound_checks import LARGEST_DRIVE_TORQUE

    study = {**PUMA, "sizing": {"requirements": {"a_iso": 10000.0}}}
    code, err, report = _run(tmp_path, study, capsys)
    assert code == 0
    sized = pd.read_csv(tmp_path / "out" / "sizing.csv")
    bound = sized["torque_bound [N*m]"].to_numpy()
    beyond = [i + 1 for i in range(len(bound)) if bound[i] > LARGEST_DRIVE_TORQUE]
    assert beyond  # the case in question: PUMA joint 2 at a_iso = 1e4 m/s^2
    joints = ", ".join(f"{j} ({bound[j - 1]:.4g} N*m)" for j in beyond)
    expected = (
        f"the sized torque bound of joint(s) {joints} exceeds any drive made "
        f"(above {LARGEST_DRIVE_TORQUE:.0e} N*m): no real arm meets these requirements here"
    )
    assert f"warning: {expected}" in err.splitlines()
    assert f"**Warning:** {expected}" in report
    manifest = json.loads((tmp_path / "out" / "run.json").read_text())
    assert expected in manifest["sizing"]["warnings"]


def test_the_drive_threshold_is_far_above_the_shipped_catalogue():
    """The argument of the threshold's docstring: well beyond the strongest shipped part."""
    from isodesign.sizing.outcome.bound_checks import LARGEST_DRIVE_TORQUE

    catalogue = REPO / "configs" / "catalogues" / "strain_wave_actuators.csv"
    strongest = pd.read_csv(catalogue)["momentary_torque [N*m]"].max()
    assert strongest == 1180.0 and 50 * strongest <= LARGEST_DRIVE_TORQUE


def test_analyse_flags_an_arm_without_rotor_inertias_and_only_it(capsys):
    """The Panda's b_iso there is that of massless rotors; the PUMA states its rotors; at a
    singular configuration (the Panda's elbow stretched) there is no a_iso or b_iso to flag."""
    warning = f"warning: {NO_ROTORS} (rotor_inertia 0), so a_iso and b_iso leave out"
    for robot, q, flagged in (
        ("panda", "0,-30,0,-120,0,90,45", True),
        ("puma560", "0,33,-24,0,87,0", False),
        ("panda", "0,0,0,0,0,90,45", None),
    ):
        assert main(["analyse", robot, f"--q={q}", "--deg", "--json"]) == 0
        captured = capsys.readouterr()
        data = json.loads(captured.out)
        if flagged is None:
            assert data["a_iso"] is None and data["b_iso"] is None
        lines = [line for line in captured.err.splitlines() if line.startswith(warning)]
        assert len(lines) == (1 if flagged else 0), captured.err
