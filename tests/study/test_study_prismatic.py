"""A study of an arm with a prismatic joint: degrees convert the revolute joints only, the
table names the prismatic joint's unit."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
import yaml
from robot_support import write_scara

from isodesign.study.runner import run_study
from isodesign.study.study_file_reader import load_study

LINK = {"mass": 2.0, "com": [0.0, 0.0, 0.05], "inertia": [0.02, 0.02, 0.01, 0.0, 0.0, 0.0]}
DRIVE = {"gear_ratio": 100.0, "rotor_inertia": 1e-5, "motor_torque_bound": 2.0}


def write_arm(folder: Path) -> Path:
    """A 6-joint arm whose third joint slides (a stretch of the PUMA-like geometry)."""
    rows = [
        {"a": 0.0, "alpha": 0.0, "d": 0.3},
        {"a": 0.0, "alpha": "-pi/2", "d": 0.1},
        {"a": 0.4, "alpha": 0.0, "d": 0.0, "type": "prismatic", "limits": [-0.2, 0.2]},
        {"a": 0.0, "alpha": "pi/2", "d": 0.4},
        {"a": 0.0, "alpha": "-pi/2", "d": 0.0},
        {"a": 0.0, "alpha": "pi/2", "d": 0.0},
    ]
    joints = [{**row, **LINK, **DRIVE} for row in rows]
    path = folder / "slider.yaml"
    path.write_text(yaml.safe_dump({"name": "slider", "dh": "modified", "joints": joints}))
    return path


def test_degrees_leave_the_slider_in_metres_and_the_table_says_so(tmp_path: Path) -> None:
    robot = write_arm(tmp_path)
    study_path = tmp_path / "study.yaml"
    values = [[10, -30, 0.1, 20, 60, 0], [0, -45, -0.15, 0, 30, 10]]
    study_path.write_text(
        yaml.safe_dump(
            {
                "name": "slider",
                "robot": str(robot),
                "configurations": {"kind": "list", "units": "deg", "values": values},
                "output": {"plots": False},
            }
        )
    )
    study = load_study(study_path)
    q = study.configurations.block(0, 2).q
    expected = np.array(values, dtype=float)
    expected[:, [0, 1, 3, 4, 5]] = np.deg2rad(expected[:, [0, 1, 3, 4, 5]])
    np.testing.assert_allclose(q, expected, rtol=1e-15)
    run_study(study, tmp_path / "out")
    with (tmp_path / "out" / "isotropy.csv").open() as table:
        header = next(csv.reader(table))
    assert header[2:8] == ["q1 [rad]", "q2 [rad]", "q3 [m]", "q4 [rad]", "q5 [rad]", "q6 [rad]"]


def test_a_scara_study_runs_on_its_file_task(tmp_path: Path) -> None:
    study_path = tmp_path / "scara_study.yaml"
    study_path.write_text(
        yaml.safe_dump(
            {
                "name": "scara",
                "robot": str(write_scara(tmp_path)),
                "variants": {"base": [1, 1, 1, 1], "planar": {"task": ["vx", "vy"]}},
                "configurations": {
                    "kind": "list",
                    "units": "deg",
                    "values": [[20, 60, 0.05, 0], [-40, 90, 0.15, 30]],
                },
                "output": {"plots": False},
            }
        )
    )
    study = load_study(study_path)
    assert str(study.robot.task) == "vx,vy,vz,wz"
    assert str(study.variant_robot("planar").task) == "vx,vy"
    run_study(study, tmp_path / "out")
    with (tmp_path / "out" / "isotropy.csv").open() as table:
        rows = list(csv.DictReader(table))
    assert [row["status"] for row in rows] == ["ok"] * 4
    assert [float(row["q3 [m]"]) for row in rows] == [0.05, 0.15, 0.05, 0.15]
    planar = [row for row in rows if row["variant"] == "planar"]
    assert all(row["b_iso [rad/s^2]"] == "" for row in planar)  # no angular component


def test_a_violated_requirement_prints_the_slider_in_metres(tmp_path: Path) -> None:
    from isodesign.study.requirements_gate import format_violations
    from isodesign.study.study_file_reader import study_configuration_text

    study_path = tmp_path / "gate.yaml"
    study_path.write_text(
        yaml.safe_dump(
            {
                "name": "gate",
                "robot": str(write_scara(tmp_path)),
                "configurations": {"kind": "list", "units": "deg", "values": [[20, 60, 0.05, 0]]},
                "requirements": {"a_iso": {"min": 1.0e6}},
                "output": {"plots": False},
            }
        )
    )
    study = load_study(study_path)
    result = run_study(study, tmp_path / "out")
    lines = format_violations(result.requirements, study_configuration_text(study))
    assert ", q = [20, 60, 0.05 m, 0] deg:" in lines[1]


def test_the_headline_names_face_sets_and_skips_what_the_task_lacks(tmp_path: Path) -> None:
    study_path = tmp_path / "headline.yaml"
    study_path.write_text(
        yaml.safe_dump(
            {
                "name": "headline",
                "robot": str(write_scara(tmp_path)),
                "variants": {"base": [1, 1, 1, 1], "planar": {"task": ["vx", "vy"]}},
                "configurations": {
                    "kind": "list",
                    "values": [[0.3, 1.0, 0.05, 0.0], [-0.7, 1.5, 0.15, 0.5]],
                },
                "output": {"plots": False},
            }
        )
    )
    result = run_study(load_study(study_path), tmp_path / "out")
    rows = {(row["variant"], row["metric"]): row for row in result.headline}
    assert rows["planar", "b_iso"]["count"] == 0
    with (tmp_path / "out" / "isotropy.csv").open() as table:
        written = {(row["variant"], int(row["config_id"])): row for row in csv.DictReader(table)}
    for (variant, metric), row in rows.items():
        if row["count"]:
            cell = written[variant, row["worst_config"]][f"{metric[0]}_limit_joint"]
            assert row["worst_joint"] == cell
    assert "+" in rows["planar", "a_iso"]["worst_joint"]  # 4 joints, 2 task directions


def test_scara_curve_figures_colour_face_sets_and_title_the_slider_in_metres(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from isodesign.plots.curve_figure import CurveFigure, joint_colour

    titles = []
    write = CurveFigure.write

    def recording_write(self, analyses, path, *, title=None):
        titles.append(title)
        return write(self, analyses, path, title=title)

    monkeypatch.setattr(CurveFigure, "write", recording_write)
    from isodesign.plots import process as plot_process

    monkeypatch.setattr(plot_process, "forking_available", lambda: False)  # drawn here, recorded
    study_path = tmp_path / "curves.yaml"
    study_path.write_text(
        yaml.safe_dump(
            {
                "name": "curves",
                "robot": str(write_scara(tmp_path)),
                "variants": {"base": [1, 1, 1, 1], "planar": {"task": ["vx", "vy"]}},
                "configurations": {"kind": "list", "units": "deg", "values": [[20, 60, 0.05, 0]]},
            }
        )
    )
    result = run_study(load_study(study_path), tmp_path / "out")
    figure = tmp_path / "out" / "plots" / "curves_config0.png"
    assert figure in result.plots and figure.read_bytes().startswith(b"\x89PNG")
    assert titles == ["curves: config_id 0, q = [20, 60, 0.05 m, 0] deg"]
    # the planar task's faces saturate three actuators: one colour per set, kept across plots
    assert joint_colour("1+3+4") == joint_colour("1+3+4") != joint_colour(1)
    assert joint_colour("2") == joint_colour(2)


def test_maps_over_a_slider_are_in_metres(tmp_path: Path) -> None:
    from isodesign.plots.plot_set import empty_figure
    from isodesign.study.outputs.plot_plans import plot_plan

    study_path = tmp_path / "grid.yaml"
    study_path.write_text(
        yaml.safe_dump(
            {
                "name": "grid",
                "robot": str(write_scara(tmp_path)),
                "configurations": {
                    "kind": "grid",
                    "units": "deg",
                    "joints": {
                        "q1": 0,
                        "q2": {"start": 10, "stop": 150, "num": 3},
                        "q3": {"start": 0.0, "stop": 0.2, "num": 3},
                        "q4": 0,
                    },
                },
            }
        )
    )
    figure = empty_figure(plot_plan(load_study(study_path)))
    bottom = figure.panels[1, 0]
    assert (bottom.get_ylabel(), bottom.get_xlabel()) == ("q2 [deg]", "q3 [m]")
    assert np.allclose(figure.x, [0.0, 0.1, 0.2]) and np.allclose(figure.y, [10, 80, 150])
