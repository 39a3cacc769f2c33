"""What the command line says once: built-in data quirks only in validate, URDF defaults as notices."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from robot_support import PANDA_URDF_SUFFIX, example_robot_urdf, write_scara

from isodesign.cli.app import main

Q = "--q=0,33,-24,0,87,0"
REPO = Path(__file__).resolve().parents[2]


def test_builtin_puma_prints_no_warning_on_analyse_or_run_validation(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["analyse", "puma560", Q, "--deg"]) == 0
    assert capsys.readouterr().err == ""
    studies = sorted(str(p) for p in (REPO / "studies").rglob("*.yaml"))
    assert main(["validate", *studies]) == 0
    assert "triangle" not in capsys.readouterr().err


def test_validate_reports_the_builtin_puma_data_once(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", "puma560"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1
    assert err[0].startswith("warning: ") and "joints.3.inertia" in err[0]
    assert "triangle inequality" in err[0]


def test_urdf_with_only_urdf_and_tip_states_its_defaults(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    urdf = example_robot_urdf(PANDA_URDF_SUFFIX)
    path = tmp_path / "panda.yaml"
    path.write_text(yaml.safe_dump({"name": "panda", "urdf": str(urdf), "tip": "panda_link8"}))
    assert main(["validate", str(path)]) == 0
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2
    assert err[0].startswith(f"notice: {path}: tip: locked panda_finger_joint1 = 0 m")
    assert err[1] == (
        f"notice: {path}: joints: not given, so every rotor inertia is taken as zero and the "
        "torque bounds are the URDF effort limits; add joints: entries with gear_ratio, "
        "rotor_inertia and a torque bound to state the drives"
    )


def test_analyse_names_the_prismatic_joint_unit(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["analyse", str(write_scara(tmp_path)), "--q=30,60,0.1,20", "--deg"]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert first == "scara at q = [0.5236, 1.047, 0.1, 0.3491] rad (joint 3 in m): status ok"
