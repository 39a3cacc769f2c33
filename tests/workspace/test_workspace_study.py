"""A study of ``kind: workspace`` through ``isodesign run``: isotropy.csv carries each row's
target and tool axis beside its joint angles, read back and checked by pinocchio."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
import yaml
from workspace_support import UR5_FILE, cone_angles, pinocchio_tool_frames, robot

from isodesign.cli.app import main

pytestmark = pytest.mark.filterwarnings("ignore::UserWarning")

STUDY = {
    "name": "ur5_workspace",
    "robot": str(UR5_FILE),
    "configurations": {
        "kind": "workspace",
        # the far end of the box is beyond the arm's reach with the tool down
        "region": {"box": {"min": [0.3, -0.4, 0.0], "max": [0.95, 0.4, 0.5]}},
        "orientation": {"axis": [0, 0, -1], "cone": 30},
        "count": 40,
        "seed": 1,
        "ik": {"solutions": "all", "seeds": 4},
    },
    "output": {"chunk_size": 25, "plots": False},
}


def write(folder: Path, configurations: dict | None = None) -> Path:
    path = folder / "study.yaml"
    data = {**STUDY, "configurations": configurations or STUDY["configurations"]}
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_isotropy_csv_carries_the_targets(tmp_path: Path) -> None:
    out = tmp_path / "out"
    assert main(["run", str(write(tmp_path)), "--out", str(out), "--quiet"]) == 0
    with (out / "isotropy.csv").open() as stream:
        rows = list(csv.DictReader(stream))
    header = list(rows[0])
    joints = [f"q{i} [rad]" for i in range(1, 7)]
    target = ["x [m]", "y [m]", "z [m]", "tool_x [-]", "tool_y [-]", "tool_z [-]"]
    assert header[2:14] == joints + target
    assert len(rows) > 40  # several solutions per target, over several chunks
    assert [int(r["config_id"]) for r in rows] == list(range(len(rows)))
    q = np.array([[float(r[c]) for c in joints] for r in rows])
    values = np.array([[float(r[c]) for c in target] for r in rows])
    points, frames = pinocchio_tool_frames(robot("ur5"), q)
    # written with %.10g: a few 1e-10 m of rounding on top of the IK tolerance
    assert np.abs(points - values[:, :3]).max() < 1e-6
    assert np.abs(frames[:, :, 2] - values[:, 3:]).max() < 1e-6
    assert cone_angles(frames, [0, 0, -1]).max() <= np.radians(30) + 1e-6
    assert {r["status"] for r in rows} <= {"ok", "gravity_overload", "singular"}
    report = (out / "report.md").read_text()
    unreachable = [line for line in report.splitlines() if "Unreachable targets:" in line]
    assert len(unreachable) == 1
    count = int(unreachable[0].split("Unreachable targets: ")[1].split()[0])
    assert count > 0  # the box's far end
    assert unreachable[0].count("[") == min(count, 20) + 1  # each position listed, "at [m]"
    reached = len({tuple(v) for v in values[:, :3].round(8).tolist()})
    assert f"40 targets, {reached} reached by {len(rows)} configurations" in report
    assert reached + count == 40


def test_a_bad_workspace_key_exits_2_naming_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = {**STUDY["configurations"], "region": {"box": {"min": [1, 0, 0], "max": [0.5, 1, 1]}}}
    path = write(tmp_path, bad)
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}: configurations.region.box: min[x] (1) is above max[x] (0.5)" in err
    assert len(err.strip().splitlines()) == 1


def test_no_reachable_target_is_an_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    far = {
        **STUDY["configurations"],
        "region": {"shell": {"centre": [0, 0, 0], "r_min": 2, "r_max": 3}},
    }
    assert main(["validate", str(write(tmp_path, far))]) == 2
    assert "configurations.region: the robot" in capsys.readouterr().err
