"""A study about loads writes f_iso, m_iso, the largest payload and the wrench curves, read back
from its files and checked against pinocchio's statics and against each other."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pinocchio as pin
import pytest
from study_support import LIST_STUDY, write_study

from isodesign.reference.pinocchio_model import build_pinocchio_model
from isodesign.study.runner import run_study
from isodesign.study.study_file_reader import load_study

LOADS_STUDY = {
    **LIST_STUDY,
    "name": "small_loads",
    "tool": [0, 0, 0.1524],
    "configurations": {
        "kind": "list",
        "units": "deg",
        "values": [[0, -135, 30, 0, 45, 0], [20, -160, 60, 10, 45, 30], [-30, -100, 0, 0, 60, 0]],
    },
    "analyses": ["isotropy", "wrench_curve", "max_payload"],
    "max_payload": {"a_iso": 1.0, "f_iso": 30},
    "requirements": {"f_iso": {"min": 30}, "together": {"a_iso": 1.0, "f_iso": 30}},
}


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> tuple[pd.DataFrame, pd.DataFrame, Path]:
    folder = tmp_path_factory.mktemp("loads")
    study = load_study(write_study(folder, LOADS_STUDY))
    run_study(study, folder / "out")
    isotropy = pd.read_csv(folder / "out" / "isotropy.csv")
    curves = pd.read_csv(folder / "out" / "wrench_curve.csv")
    return isotropy, curves, folder / "study.yaml"


def test_the_force_and_moment_columns_are_pinocchios_statics(written) -> None:
    isotropy, _, study_file = written
    robot = load_study(study_file).robot
    ref = build_pinocchio_model(robot)
    lower, upper = robot.torque_lower, robot.torque_upper
    for _, row in isotropy.iterrows():
        q = row[[f"q{i} [rad]" for i in range(1, 7)]].to_numpy(float)
        gravity = np.array(pin.computeGeneralizedGravity(ref.model, ref.data, q))
        jacobian = ref.tool_jacobian(q)
        slack = np.minimum(upper - gravity, gravity - lower)
        force = np.min(slack / np.linalg.norm(jacobian[:3], axis=0))
        moment = np.min(slack / np.linalg.norm(jacobian[3:], axis=0))
        assert row["f_iso [N]"] == pytest.approx(force, rel=1e-8)
        assert row["m_iso [N*m]"] == pytest.approx(moment, rel=1e-8)
        assert row["max_payload [kg]"] > 0.0


def test_each_wrench_curve_runs_from_the_pure_acceleration_to_the_pure_load(written) -> None:
    isotropy, curves, _ = written
    assert list(curves.columns) == [
        "variant",
        "config_id",
        "curve",
        "vertex",
        "f [N]",
        "a [m/s^2]",
        "m [N*m]",
        "b [rad/s^2]",
        "limit_joint",
    ]
    for _, row in isotropy.iterrows():
        mine = curves[curves["config_id"] == row["config_id"]]
        for name, x, y, x_end, y_start in (
            ("a-f", "f [N]", "a [m/s^2]", "f_iso [N]", "a_iso [m/s^2]"),
            ("b-m", "m [N*m]", "b [rad/s^2]", "m_iso [N*m]", "b_iso [rad/s^2]"),
        ):
            curve = mine[mine["curve"] == name].sort_values("vertex")
            other = [c for c in ("f [N]", "a [m/s^2]", "m [N*m]", "b [rad/s^2]") if c not in (x, y)]
            assert curve[other].isna().all().all()
            assert curve[x].iloc[0] == 0.0 and curve[y].iloc[-1] == 0.0
            assert curve[y].iloc[0] == pytest.approx(row[y_start], rel=1e-9)
            assert curve[x].iloc[-1] == pytest.approx(row[x_end], rel=1e-9)
            assert np.all(np.diff(curve[x]) > 0) and np.all(np.diff(curve[y]) < 0)
