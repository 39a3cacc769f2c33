"""What a designer sees of a sizing on the terminal and in report.md, captured from the CLI."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from isodesign.cli.app import main
from isodesign.description import load_robot

pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality")

REQUIREMENTS = {"a_iso": 2.0, "b_iso": 10.0, "e_max": 0.3}
STUDY = {
    "name": "cli_sizing",
    "robot": "puma560",
    "tool": [0, 0, 0.1524],
    "configurations": {
        "kind": "list",
        "units": "deg",
        "values": [[0, 33, -24, 0, 87, 0], [10, -20, 150, 30, 60, 0], [0, -45, 160, 0, 45, 0]],
    },
    "analyses": ["isotropy"],
    "output": {"plots": False},
}


def _run(tmp_path: Path, capsys: pytest.CaptureFixture[str], sizing: dict) -> tuple[int, str, str]:
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump({**STUDY, "sizing": sizing}))
    code = main(["run", str(path), "--out", str(tmp_path / "out")])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_a_sized_design_is_printed_and_reported(tmp_path, capsys):
    code, out, err = _run(tmp_path, capsys, {"requirements": REQUIREMENTS})
    assert code == 0, err
    table = pd.read_csv(tmp_path / "out" / "sizing.csv")
    robot = load_robot("puma560")
    lines = out.splitlines()
    start = lines.index("sizing (convex, min_cost): optimal, re-verified at 3 configurations")
    assert lines[start + 1].strip() == (
        "sized for the study's tool [0, 0, 0.1524] m and payload 0 kg"
    )
    start += 1
    header = lines[start + 1].split()
    assert header[:3] == ["joint", "bound", "[N*m]"] and "driving" in header
    for joint in range(1, 7):
        row = lines[start + 1 + joint].split()
        before = np.minimum(robot.torque_upper, -robot.torque_lower)[joint - 1]
        after = table["torque_bound [N*m]"][joint - 1]
        assert row[0] == str(joint)
        assert float(row[1]) == pytest.approx(before, rel=1e-3)
        assert row[2] == "->" and float(row[3]) == pytest.approx(after, rel=1e-3)
        assert float(row[4]) == pytest.approx(100 * (after / before - 1), rel=1e-2, abs=0.01)
        assert row[6] == str(table["driving_config"][joint - 1])
        assert row[-3] == "no"
        assert float(row[-2]) == pytest.approx(robot.joints[joint - 1].inertial.mass, rel=1e-3)
        assert float(row[-1]) == 0.0
    report = (tmp_path / "out" / "report.md").read_text()
    assert "| joint | bound [N*m] | change | driving config |" in report
    assert "analysed as variant `sized`" in report


def test_every_infeasibility_reason_is_printed_and_reported(tmp_path, capsys):
    caps = [None, 50.0, None, None, None, None]
    code, _, err = _run(tmp_path, capsys, {"requirements": REQUIREMENTS, "caps": caps})
    assert code == 1
    manifest = json.loads((tmp_path / "out" / "run.json").read_text())["sizing"]
    need = manifest["least_bounds"][1]
    assert need > 50.0
    assert "sizing found no design: status infeasible" in err
    assert manifest["message"] in err  # the reason run.json holds, on the terminal too
    assert f"joint 2 needs {need:.6g} N*m at configuration" in err and "cap of 50 N*m" in err
    assert "proof: closed form" in err
    report = (tmp_path / "out" / "report.md").read_text()
    assert manifest["message"] in report and f"joint 2 needs {need:.6g} N*m" in report
    assert "`sized`" not in report, "the report names no sized variant that does not exist"
    assert not (tmp_path / "out" / "sizing.csv").exists(), "no design, no sizing.csv"


def test_a_stale_sizing_csv_is_removed_when_no_design_is_found(tmp_path, capsys):
    assert _run(tmp_path, capsys, {"requirements": REQUIREMENTS})[0] == 0
    assert (tmp_path / "out" / "sizing.csv").exists()
    caps = [None, 50.0, None, None, None, None]
    assert _run(tmp_path, capsys, {"requirements": REQUIREMENTS, "caps": caps})[0] == 1
    assert not (tmp_path / "out" / "sizing.csv").exists()


def test_a_near_singular_configuration_that_dominates_is_named_and_can_be_left_out(
    tmp_path, capsys
):
    values = [*STUDY["configurations"]["values"], [0, 33, 90, 0, 0.05, 0]]  # q5 near 0: wrist
    configurations = {"kind": "list", "units": "deg", "values": values}
    path = tmp_path / "study.yaml"
    sizing = {"requirements": REQUIREMENTS}
    path.write_text(yaml.safe_dump({**STUDY, "configurations": configurations, "sizing": sizing}))
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 0
    captured = capsys.readouterr()
    assert "warning: a few near-singular configurations dominate the design" in captured.err
    assert "configuration 3 (kappa(J)" in captured.err
    assert "sizing.exclude: {kappa_J_above: 1000}" in captured.err
    report = (tmp_path / "out" / "report.md").read_text()
    assert "near-singular configurations dominate" in report
    sizing["exclude"] = {"kappa_J_above": 1000}
    path.write_text(yaml.safe_dump({**STUDY, "configurations": configurations, "sizing": sizing}))
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 0
    captured = capsys.readouterr()
    assert "1 configuration(s) with kappa(J) > 1000 left out" in captured.out
    assert "dominate" not in captured.err
    manifest = json.loads((tmp_path / "out" / "run.json").read_text())["sizing"]
    assert manifest["excluded"] == {"kappa_J_above": 1000.0, "count": 1, "config_ids": [3]}
