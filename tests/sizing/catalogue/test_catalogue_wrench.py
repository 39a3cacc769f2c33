"""Catalogue selection with a force and a moment asked: the exact search agrees with the
enumeration whose rows add pinocchio's ``F |J_v[:, i]| + M |J_w[:, i]|`` (no mass in it)."""

from __future__ import annotations

import numpy as np
import pytest
from catalogue_support import enumerate_selections, options_of, seeded_catalogue
from conftest import regular_configurations

from isodesign.reference.pinocchio_model import build_pinocchio_model
from isodesign.sizing.coefficients import RequirementLevels
from isodesign.sizing.run import size_design
from isodesign.sizing.sizing_block import SizingSpec

pytestmark = pytest.mark.filterwarnings("ignore:.*rpm at the motor")

FORCE, MOMENT = 30.0, 4.0


def statics_torque(robot, q) -> np.ndarray:
    ref = build_pinocchio_model(robot)
    rows = []
    for config in q:
        jacobian = ref.tool_jacobian(config)
        rows.append(
            FORCE * np.linalg.norm(jacobian[:3], axis=0)
            + MOMENT * np.linalg.norm(jacobian[3:], axis=0)
        )
    return np.array(rows)


@pytest.mark.parametrize("seed", [2, 3])
def test_selection_with_a_wrench_equals_the_enumeration(puma, tmp_path, seed):
    q = regular_configurations(puma, 12, seed=seed)
    moving = RequirementLevels(a=2.0, b=8.0, e=0.5)
    statics = statics_torque(puma, q)
    # parts sized around the requirement with the push, so the push decides some choices
    path, allowed = seeded_catalogue(tmp_path, puma, q, moving, seed, per_joint=3)
    spec = SizingSpec.model_validate(
        {
            "method": "catalogue",
            "catalogue": str(path),
            "objective": "min_mass",
            "requirements": {
                "a_iso": 2.0,
                "b_iso": 8.0,
                "e_max": 0.5,
                "f_iso": FORCE,
                "m_iso": MOMENT,
            },
            "allowed": allowed,
        }
    )
    result = size_design(spec, puma, q)
    best, choice, feasible = enumerate_selections(
        puma, q, moving, options_of(path, allowed, 6),
        carries_masses=True, objective="min_mass", statics=statics,
    )  # fmt: skip
    _, plain, _ = enumerate_selections(
        puma, q, moving, options_of(path, allowed, 6), carries_masses=True, objective="min_mass"
    )
    assert plain is not None  # without the push a combination works; with it, another or none
    assert choice != plain
    if choice is None:
        assert result.status == "infeasible" and feasible == 0
        return
    assert result.status == "optimal", result.message
    assert tuple(result.tables["bom"]["part"]) == choice
    assert result.objective == pytest.approx(best, rel=1e-12)
    assert result.verification is not None and result.verification.met
