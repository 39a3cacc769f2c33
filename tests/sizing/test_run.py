"""``size_design`` end to end: tables, re-verification, infeasibility, budget, Pareto, the study."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from isodesign.dynamics.compiled import evaluate_operational
from isodesign.errors import ConfigError
from isodesign.sizing.coefficients import requirement_coefficients
from isodesign.sizing.outcome.sizing_table import SIZING_COLUMNS, write_sizing_tables
from isodesign.sizing.problem import requirement_levels
from isodesign.sizing.run import size_design
from isodesign.sizing.sizing_block import SizingSpec

REQUIREMENTS = {"a_iso": 5.0, "b_iso": 20.0, "e_max": 0.5}
VERIFY_TOLERANCE = 1e-6
PAPER_SCALE = [1, 1.15, 1.15, 1, 1, 1]
NEAR_SINGULAR = 1e-5
"""Wrist angle q5 [rad] close enough to the singularity for the divergence to dominate."""
STUDY = Path(__file__).resolve().parents[2] / "studies" / "puma560_plus15.yaml"


def test_min_cost_result_table_and_reanalysis(puma, puma_q, tmp_path):
    spec = SizingSpec.model_validate(
        {
            "requirements": REQUIREMENTS,
            "cost": [1, 1, 1, 2, 2, 2],
            "shared_motors": [[4, 5, 6]],
            "pareto": {"scales": [0.5, 1.0, 2.0]},
        }
    )
    result = size_design(spec, puma, puma_q)
    assert result.status == "optimal" and result.found
    assert tuple(result.table.columns[: len(SIZING_COLUMNS)]) == SIZING_COLUMNS
    assert result.verification is not None and result.verification.met
    assert result.verification.worst_margin >= -VERIFY_TOLERANCE
    np.testing.assert_allclose(result.robot.torque_upper, result.torque_bound)
    np.testing.assert_allclose(result.robot.torque_lower, -result.torque_bound)
    # Joints neither at a bound nor driven by a shared partner bind at >= 1 configuration.
    motor = result.table["motor_torque_bound [N*m]"].to_numpy()
    np.testing.assert_allclose(motor[3:], motor[3], rtol=1e-6)
    driver = 3 + int(np.argmax(result.binding_config_count[3:]))
    assert np.all(result.binding_config_count[:3] >= 1) and result.binding_config_count[driver] >= 1
    for key in ("objective", "solver", "status", "iterations", "solve_time_s", "objective_value"):
        assert key in result.manifest
    assert result.manifest["solver"].startswith("closed form")
    assert [row["status"] for row in result.manifest["pareto"]] == ["optimal"] * 3
    written = write_sizing_tables(result, tmp_path)
    assert [p.name for p in written.values()] == ["sizing.csv", "sizing_pareto.csv"]
    # written without pandas, in the bytes pandas writes
    pandas_text = result.table.to_csv(index=False, float_format="%.10g", lineterminator="\n")
    assert (tmp_path / "sizing.csv").read_text() == pandas_text
    read = pd.read_csv(tmp_path / "sizing.csv")
    np.testing.assert_allclose(read["torque_bound [N*m]"], result.torque_bound, rtol=1e-9)
    assert not list(tmp_path.glob(".*.tmp"))


def test_infeasible_caps_reported_not_raised(puma, puma_q):
    levels = requirement_levels(SizingSpec.model_validate({"requirements": REQUIREMENTS}))
    required = requirement_coefficients(evaluate_operational(puma, puma_q)).required_symmetric(
        levels
    )
    caps = [None] * 6
    caps[1] = 0.5 * float(required[:, 1].max())
    result = size_design(
        SizingSpec.model_validate({"requirements": REQUIREMENTS, "caps": caps}), puma, puma_q
    )
    assert result.status == "infeasible" and not result.found
    assert result.robot is None
    assert (result.limiting_joint, result.limiting_config) == (2, int(np.argmax(required[:, 1])))
    assert result.manifest["limiting_joint"] == 2
    assert result.table is None, "no design, no sizing.csv (the reasons are in the manifest)"


def test_singular_configuration_reported(puma, puma_q):
    q = np.vstack([puma_q[:3], [0.1, -0.4, 0.9, 0.2, 0.0, 0.0]])
    result = size_design(SizingSpec.model_validate({"requirements": REQUIREMENTS}), puma, q)
    assert result.status == "infeasible"
    assert result.limiting_config == 3
    assert "singular" in result.message
    # The joint named is the one whose normalised requirement diverges first on approach.
    near = q[3].copy()
    near[4] = NEAR_SINGULAR
    op = evaluate_operational(puma, near[None])
    growth = np.linalg.norm(op.reflected[0], axis=1) / puma.torque_upper
    assert result.limiting_joint == int(np.argmax(growth)) + 1
    assert f"joint {result.limiting_joint}" in result.message


def test_paper_budget_spent_optimally(puma, puma_q):
    spec = SizingSpec.model_validate(
        {
            "objective": "max_scale",
            "requirements": REQUIREMENTS,
            "budget": {"kind": "torque", "match_scale": PAPER_SCALE},
            "compare_with_scale": PAPER_SCALE,
        }
    )
    result = size_design(spec, puma, puma_q)
    assert result.status == "optimal"
    budget = 0.15 * (puma.torque_upper[1] + puma.torque_upper[2])
    assert result.manifest["budget"] == pytest.approx(budget, rel=1e-12)
    assert np.sum(result.torque_bound - puma.torque_upper) == pytest.approx(budget, rel=1e-7)
    at_baseline = result.table["at_lower_bound"].to_numpy()
    assert np.all(result.binding_config_count[~at_baseline] >= 1)
    table = result.tables["comparison"].set_index("design")
    assert list(table.index) == ["base", "scaled", "optimal"]
    assert table.loc["optimal", "scale [-]"] == pytest.approx(result.scale, rel=VERIFY_TOLERANCE)
    assert table.loc["optimal", "scale [-]"] >= table.loc["scaled", "scale [-]"] * (1 - 1e-9)
    assert table.loc["scaled", "added_torque [N*m]"] == pytest.approx(budget, rel=1e-12)
    assert table.loc["optimal", "added_torque [N*m]"] == pytest.approx(budget, rel=1e-7)


def test_wrong_joint_counts_raise_config_error(puma, puma_q):
    spec = SizingSpec.model_validate({"requirements": REQUIREMENTS, "cost": [1, 1]})
    with pytest.raises(ConfigError, match=r"sizing\.cost: has 2 entries"):
        size_design(spec, puma, puma_q)
    with pytest.raises(ConfigError, match="q: q has 5 columns"):
        size_design(SizingSpec.model_validate({"requirements": REQUIREMENTS}), puma, puma_q[:, :5])


def test_plus15_study_validates_and_its_sizing_is_optimal():
    loader = pytest.importorskip("isodesign.study.study_file_reader")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        study = loader.load_study(STUDY)
    assert isinstance(study.spec.sizing, SizingSpec)
    result = size_design(
        study.spec.sizing, study.robot, np.deg2rad([[0, 15.2, 161.3, 94.4, -88.2, 0]])
    )
    assert result.status == "optimal"
    assert result.verification.met
