"""Variants with their own operational point and payload (the paper study's wrist vs tool)."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from study_support import LIST_STUDY, write_study

from isodesign.analysis.isotropy import isotropy
from isodesign.description import load_robot
from isodesign.description.robot import Payload
from isodesign.dynamics.compiled import evaluate_operational
from isodesign.errors import ConfigError
from isodesign.study import load_study, run_study

pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality")

AGREEMENT = 1e-9
"""Relative agreement of the table with a direct analysis (the CSV keeps 10 digits)."""

TOOL = [0.0, 0.0, 0.1524]
VARIANTS = {
    "wrist": {"tool": [0, 0, 0]},
    "tool": {"tool": TOOL, "scale": [1, 1.15, 1.15, 1, 1, 1]},
    "held": {"tool": TOOL, "payload": {"mass": 2.0}},
}


@pytest.fixture(scope="module")
def table(tmp_path_factory: pytest.TempPathFactory) -> pd.DataFrame:
    folder = tmp_path_factory.mktemp("variants")
    study = load_study(write_study(folder, LIST_STUDY, variants=VARIANTS))
    result = run_study(study, folder / "out")
    return pd.read_csv(result.files["isotropy"])


def _direct(tool: list[float], scale: list[float], payload: Payload | None) -> object:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        robot = load_robot("puma560", tool=tool, payload=payload)
    q = np.radians(np.array(LIST_STUDY["configurations"]["values"], dtype=float))
    s = np.array(scale)
    return isotropy(evaluate_operational(robot, q), robot.torque_lower * s, robot.torque_upper * s)


@pytest.mark.parametrize(
    ("variant", "tool", "scale", "payload"),
    [
        ("wrist", [0, 0, 0], [1] * 6, None),
        ("tool", TOOL, [1, 1.15, 1.15, 1, 1, 1], None),
        ("held", TOOL, [1] * 6, Payload(2.0)),
    ],
)
def test_each_variant_is_analysed_on_its_own_robot(table, variant, tool, scale, payload):
    rows = table[(table["variant"] == variant) & (table["status"] == "ok")]
    direct = _direct(tool, scale, payload)
    ok = direct.status == "ok"
    np.testing.assert_allclose(rows["b_iso [rad/s^2]"], direct.b_iso[ok], rtol=AGREEMENT)
    np.testing.assert_allclose(rows["kappa_Ew [-]"], direct.kappa_Ew[ok], rtol=AGREEMENT)
    np.testing.assert_allclose(rows["e_max [-]"], direct.e_max[ok], rtol=AGREEMENT)


def test_moving_the_tool_changes_b_but_not_a(table):
    wrist = table[table["variant"] == "wrist"].reset_index()
    held = table[table["variant"] == "held"].reset_index()
    ok = wrist["status"] == "ok"
    assert not np.allclose(wrist["b_iso [rad/s^2]"][ok], held["b_iso [rad/s^2]"][ok])


def test_a_variant_tool_of_wrong_length_is_refused(tmp_path: Path):
    path = write_study(tmp_path, LIST_STUDY, variants={"bad": {"tool": [0, 0]}})
    with pytest.raises(ConfigError, match=r"study.yaml: variants\.bad\.tool: "):
        load_study(path)


def test_an_unknown_variant_key_is_refused(tmp_path: Path):
    path = write_study(tmp_path, LIST_STUDY, variants={"bad": {"tol": [0, 0, 0]}})
    with pytest.raises(ConfigError, match=r"variants\.bad\.tol: unknown key"):
        load_study(path)
