"""The example duty-cycle study end to end: ``isodesign run`` on a UR5 with eRob drives, its
tables read back and every figure checked independently (pinocchio's rnea on the URDF itself,
trapezoidal integrals of the trajectory file, the cycle's own limits and waypoints)."""

from __future__ import annotations

import csv
import json
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import pytest
import yaml
from PIL import Image

from isodesign.cli.app import main

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "studies" / "examples" / "ur5_erob_pick_place.yaml"
URDF = REPO / "studies" / "examples" / "robots" / "ur5.urdf"
GEAR = 100.0
ROTOR = np.array([277434e-9] * 3 + [47767e-9] * 3)  # kg*m^2, as the robot file states them
RATED = np.array([87.0] * 3 + [10.0] * 3)
TOLERANCE = 1e-9
"""Relative: the trajectory file holds every float at full precision."""
TABLE_TOLERANCE = 1e-8
"""Relative: duty_cycle.csv is written with the study's float format (10 significant digits)."""


def _rows(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as stream:
        return list(csv.DictReader(stream))


def _columns(path: Path) -> dict[str, np.ndarray]:
    rows = _rows(path)
    return {key: np.array([float(row[key]) for row in rows]) for key in rows[0]}


@pytest.fixture(scope="module")
def example_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[int, Path]:
    out = tmp_path_factory.mktemp("duty") / "out"
    code = main(["run", str(EXAMPLE), "--out", str(out)])
    return code, out


def _pinocchio(payload: float) -> tuple[Any, Any]:
    """The UR5 URDF in pinocchio, rotors as armature, ``payload`` [kg] a point mass at tool0."""
    model = pin.buildModelFromUrdf(str(URDF))
    model.armature[:] = GEAR**2 * ROTOR
    frame = model.frames[model.getFrameId("tool0")]
    point = pin.Inertia(payload, frame.placement.translation, np.zeros((3, 3)))
    model.inertias[frame.parentJoint] = model.inertias[frame.parentJoint] + point
    return model, model.createData()


def test_example_passes_and_writes_its_duty_files(example_run: tuple[int, Path]) -> None:
    code, out = example_run
    assert code == 0
    for name in ("duty_cycle.csv", "trajectories/pick_place.csv", "trajectories/wave.csv"):
        assert (out / name).is_file()
    timings = json.loads((out / "run.json").read_text())["timings_s"]
    assert timings["duty_cycles_read"] > 0 and timings["duty_cycles_evaluate"] > 0
    report = (out / "report.md").read_text()
    assert "## Duty cycles" in report
    assert "| duty cycle pick_place within the drive ratings | pass |" in report
    assert "| holding torque within the rated torque | pass |" in report


def test_example_draws_each_cycle_on_each_variant(example_run: tuple[int, Path]) -> None:
    _, out = example_run
    manifest = json.loads((out / "run.json").read_text())
    duty_plots = sorted(p for p in manifest["plots"] if p.startswith("plots/duty_"))
    assert duty_plots == ["plots/duty_pick_place_base.png", "plots/duty_wave_base.png"]
    for plot in duty_plots:
        with Image.open(out / plot) as image:  # no thermal data: torque and torque-speed only
            assert image.size == (920, 1480)
        assert plot in (out / "report.md").read_text()
    assert manifest["timings_s"]["duty_cycles_plots"] > 0


@pytest.mark.parametrize("cycle", ["pick_place", "wave"])
def test_trajectory_torques_equal_rnea_on_the_urdf(
    example_run: tuple[int, Path], cycle: str
) -> None:
    data = _columns(example_run[1] / "trajectories" / f"{cycle}.csv")
    q, qd, qdd, tau = (
        np.column_stack([data[f"{kind}{j} [{unit}]"] for j in range(1, 7)])
        for kind, unit in (("q", "rad"), ("qd", "rad/s"), ("qdd", "rad/s^2"), ("tau", "N*m"))
    )
    payload = data.get("payload [kg]", np.zeros(q.shape[0]))
    models = {mass: _pinocchio(mass) for mass in np.unique(payload)}
    rows = range(0, q.shape[0], 7)
    expected = np.array([pin.rnea(*models[payload[k]], q[k], qd[k], qdd[k]) for k in rows])
    scale = np.max(np.abs(expected))
    np.testing.assert_allclose(tau[list(rows)], expected, rtol=0, atol=TOLERANCE * scale)


def _statistics(t: np.ndarray, tau: np.ndarray, qd: np.ndarray) -> dict[str, float]:
    """The duty statistics by numpy's trapezoid rule over the samples (one period)."""
    period = t[-1] - t[0]
    power = tau * qd
    moving = np.trapezoid(np.abs(qd), t)
    cubic = (
        np.trapezoid(np.abs(tau) ** 3 * np.abs(qd), t) / moving
        if moving > 0
        else np.trapezoid(np.abs(tau) ** 3, t) / period
    ) ** (1 / 3)
    return {
        "peak_torque [N*m]": np.max(np.abs(tau)),
        "rms_torque [N*m]": np.sqrt(np.trapezoid(tau**2, t) / period),
        "average_torque [N*m]": cubic,
        "max_speed [rad/s]": np.max(np.abs(qd)),
        "mean_speed [rad/s]": np.trapezoid(np.abs(qd), t) / period,
        "energy [J]": np.trapezoid(np.maximum(power, 0), t),
        "regenerated_energy [J]": np.trapezoid(np.maximum(-power, 0), t),
    }


def test_duty_table_equals_the_trajectory_files_integrated(example_run: tuple[int, Path]) -> None:
    out = example_run[1]
    table = _rows(out / "duty_cycle.csv")
    assert [(r["cycle"], r["joint"]) for r in table][:2] == [
        ("pick_place", "shoulder_pan_joint"),
        ("pick_place", "shoulder_lift_joint"),
    ]
    assert len(table) == 12  # one variant, two cycles, six joints
    for row in table:
        data = _columns(out / "trajectories" / f"{row['cycle']}.csv")
        j = [r["joint"] for r in table if r["cycle"] == row["cycle"]].index(row["joint"]) + 1
        expected = _statistics(data["t [s]"], data[f"tau{j} [N*m]"], data[f"qd{j} [rad/s]"])
        for column, value in expected.items():
            assert float(row[column]) == pytest.approx(value, rel=TABLE_TOLERANCE, abs=1e-12)


def test_each_rating_its_utilisation_and_the_binding_check(example_run: tuple[int, Path]) -> None:
    pairs = {
        "peak_torque [N*m]": ("repeated_peak_torque [N*m]", "peak_utilisation [-]"),
        "rms_torque [N*m]": ("rated_torque [N*m]", "rms_utilisation [-]"),
        "max_speed [rad/s]": ("max_speed_rating [rad/s]", "speed_utilisation [-]"),
        "average_torque [N*m]": ("average_torque_limit [N*m]", "average_torque_utilisation [-]"),
    }
    for row in _rows(example_run[1] / "duty_cycle.csv"):
        j = int(row["joint"] in ("wrist_1_joint", "wrist_2_joint", "wrist_3_joint"))
        assert float(row["rated_torque [N*m]"]) == (87, 10)[j]
        assert float(row["repeated_peak_torque [N*m]"]) == (204, 36)[j]
        assert float(row["average_torque_limit [N*m]"]) == (140, 14)[j]
        assert float(row["max_speed_rating [rad/s]"]) == pytest.approx(np.pi)
        shares = {
            share: float(row[demand]) / float(row[rating])
            for demand, (rating, share) in pairs.items()
        }
        for share, value in shares.items():
            assert float(row[share]) == pytest.approx(value, rel=TABLE_TOLERANCE)
        binding = max(shares, key=lambda name: shares[name])
        assert row["binding_rating"] == {s: d for d, (_, s) in pairs.items()}[binding].split()[0]
        assert float(row["margin [-]"]) == pytest.approx(1 - shares[binding], abs=1e-9)
        assert row["not_rated"] == "bus_voltage;max_winding_temperature"


def test_generated_cycle_reaches_its_waypoints_within_its_limits(
    example_run: tuple[int, Path],
) -> None:
    spec = yaml.safe_load(EXAMPLE.read_text())["duty_cycles"]["pick_place"]
    data = _columns(example_run[1] / "trajectories" / "pick_place.csv")
    t = data["t [s]"]
    q, qd, qdd = (
        np.rad2deg(np.column_stack([data[f"{kind}{j} [{unit}]"] for j in range(1, 7)]))
        for kind, unit in (("q", "rad"), ("qd", "rad/s"), ("qdd", "rad/s^2"))
    )
    limits = spec["limits"]
    assert np.all(np.abs(qd) <= np.array(limits["velocity"]) * (1 + 1e-9))
    assert np.all(np.abs(qdd) <= np.array(limits["acceleration"]) * (1 + 1e-9))
    jerk = np.diff(qdd, axis=0) / np.diff(t)[:, None]
    assert np.all(np.abs(jerk) <= np.array(limits["jerk"]) * (1 + 1e-6))
    np.testing.assert_allclose(q[0], spec["waypoints"][0]["q"], atol=1e-9)
    np.testing.assert_allclose(q[-1], spec["waypoints"][0]["q"], atol=1e-9)  # closed
    pick = np.flatnonzero(np.all(np.abs(q - spec["waypoints"][1]["q"]) < 1e-9, axis=1))
    assert pick.size and t[pick[-1]] - t[pick[0]] == pytest.approx(0.3, abs=2e-3)  # the dwell
    assert np.all(np.abs(qd[pick[1:-1]]) < 1e-9)  # at rest between arriving and leaving
    payload = data["payload [kg]"]
    assert np.all(payload[: pick[0]] == 0) and np.all(payload[pick[0] + 1 : pick[-1]] == 3.0)


def _grid(spec: dict[str, Any]) -> np.ndarray:
    """The study's grid configurations [rad], in the order of its config_ids (q1 slowest)."""
    axes = [
        np.linspace(v["start"], v["stop"], v["num"]) if isinstance(v, dict) else np.array([v])
        for v in spec["joints"].values()
    ]
    mesh = np.meshgrid(*axes, indexing="ij")
    return np.deg2rad(np.column_stack([m.ravel() for m in mesh]))


def test_holding_torques_equal_pinocchio_gravity_over_the_grid(
    example_run: tuple[int, Path],
) -> None:
    """The largest |g_i(q)| with the 3 kg picked, over the grid: exact from the evaluation,
    rounded in the report's holding table."""
    from isodesign.study import load_study
    from isodesign.study.duty_cycles.evaluation import evaluate_study_duty

    configurations = _grid(yaml.safe_load(EXAMPLE.read_text())["configurations"])
    model, data = _pinocchio(3.0)
    gravity = np.abs([pin.computeGeneralizedGravity(model, data, q) for q in configurations])
    study = load_study(EXAMPLE)
    holding = evaluate_study_duty(study, [("base", study.robot, np.ones(6))]).holding
    report = (example_run[1] / "report.md").read_text()
    rows = [line.split(" | ") for line in report.splitlines() if line.startswith("| base | ")]
    rows = [cells for cells in rows if cells[1].endswith("_joint")]
    assert len(holding) == len(rows) == 6
    for j, (h, cells) in enumerate(zip(holding, rows, strict=True)):
        worst = gravity[:, j].max()
        assert h.torque == pytest.approx(worst, rel=TOLERANCE, abs=1e-12)
        assert gravity[h.config_id, j] == pytest.approx(worst, rel=TOLERANCE, abs=1e-12)
        assert h.rated_torque == RATED[j] and float(cells[4]) == RATED[j]
        assert float(cells[2]) == pytest.approx(worst, rel=5e-4, abs=1e-12)


def test_a_drive_that_meets_the_peak_but_not_its_rms_fails_the_gate(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Halving joint 2's drive (its ratings scale with it) keeps the peak within the repeated
    peak torque (80.8 of 102 N*m) but puts the RMS torque (51.7 N*m) and the holding torque
    (78.7 N*m) over the 43.5 N*m rated torque."""
    folder = tmp_path / "study"
    shutil.copytree(EXAMPLE.parent, folder, ignore=shutil.ignore_patterns("*.yaml"))
    shutil.copy(EXAMPLE.parent / "robots" / "ur5_erob.yaml", folder / "robots")
    data = yaml.safe_load(EXAMPLE.read_text())
    data["variants"] = {"base": [1] * 6, "half": [1, 0.5, 1, 1, 1, 1]}
    data["requirements"]["variants"] = ["half"]
    data["output"]["plots"] = False
    target = folder / "s.yaml"
    target.write_text(yaml.safe_dump(data, sort_keys=False))
    code = main(["run", str(target), "--out", str(tmp_path / "out")])
    printed = capsys.readouterr()
    assert code == 1
    text = printed.out + printed.err
    assert "requirement duty cycle pick_place within the drive ratings not met:" in text
    assert "variant half, joint shoulder_lift_joint: rms_torque utilisation 1.19" in text
    assert "variant half, joint shoulder_lift_joint: |g| = 78.68" in text
    rows = {
        (r["variant"], r["cycle"], r["joint"]): r
        for r in _rows(tmp_path / "out" / "duty_cycle.csv")
    }
    half = rows[("half", "pick_place", "shoulder_lift_joint")]
    base = rows[("base", "pick_place", "shoulder_lift_joint")]
    assert half["binding_rating"] == "rms_torque" and float(half["margin [-]"]) < 0
    assert float(half["peak_utilisation [-]"]) < 1
    assert float(half["rated_torque [N*m]"]) == 43.5
    assert float(half["rms_torque [N*m]"]) == float(base["rms_torque [N*m]"])
