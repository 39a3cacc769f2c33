"""The 7-joint example: the Panda's drives selected from the shipped catalogue, re-analysed."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from isodesign.description import load_robot
from isodesign.sizing.catalogue.parts import load_actuators
from isodesign.sizing.design import sized_robot
from isodesign.sizing.outcome.verify import verify_design
from isodesign.sizing.problem import requirement_levels
from isodesign.study.runner import run_study
from isodesign.study.study_file_reader import load_study

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "studies" / "examples" / "panda_catalogue.yaml"
CATALOGUE = ROOT / "configs" / "catalogues" / "strain_wave_actuators.csv"

pytestmark = pytest.mark.filterwarnings("ignore:.*rpm at the motor")


def test_panda_example_selects_shipped_drives_that_meet_the_requirements(tmp_path):
    study = load_study(EXAMPLE)
    started = time.perf_counter()
    result = run_study(study, tmp_path)
    assert time.perf_counter() - started < 120.0
    assert result.passed and result.sizing.status == "optimal", result.sizing.message
    iso = pd.read_csv(tmp_path / "isotropy.csv")
    selected = iso[iso["variant"] == "selected"]
    assert len(selected) == study.configurations.count and (selected["status"] == "ok").all()
    levels = study.spec.sizing.requirements
    assert (selected["a_iso [m/s^2]"] >= levels.a_iso * (1 - 1e-9)).all()
    assert (selected["b_iso [rad/s^2]"] >= levels.b_iso * (1 - 1e-9)).all()
    assert (selected["e_max [-]"] >= levels.e_max * (1 - 1e-9)).all()

    bom = pd.read_csv(tmp_path / "bom.csv", keep_default_na=False)
    parts = {p.name: p for p in load_actuators(CATALOGUE).parts}
    chosen = [parts[name] for name in bom["part"]]
    allowed = study.spec.sizing.allowed
    assert all(p.name in allowed[j + 1] for j, p in enumerate(chosen))
    np.testing.assert_allclose(bom["repeated_peak_torque [N*m]"], [p.torque_bound for p in chosen])
    assert bom["mass [kg]"].sum() == pytest.approx(sum(p.mass for p in chosen))

    # optimality, checked independently: a lighter allowed part at any one joint fails the
    # re-analysis (the Panda's links carry its own drives: nothing carried is added)
    robot = load_robot("panda")
    q = study.configurations.block(0, study.configurations.count).q
    req = requirement_levels(study.spec.sizing)

    def meets(design_parts) -> bool:
        design = sized_robot(
            robot,
            torque_bound=np.array([p.torque_bound for p in design_parts]),
            gear_ratio=np.array([p.gear_ratio for p in design_parts]),
            rotor_inertia=np.array([p.rotor_inertia for p in design_parts]),
        )
        return verify_design(design, q, req).met

    assert meets(chosen)
    for j, part in enumerate(chosen):
        for name in allowed[j + 1]:
            if parts[name].mass < part.mass:
                assert not meets([*chosen[:j], parts[name], *chosen[j + 1 :]]), (j + 1, name)
