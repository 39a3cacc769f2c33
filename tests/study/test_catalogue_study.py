"""The shipped catalogue example end to end: the selected drives re-analysed by the analysis
code as variant ``selected`` meet the requirements at every configuration, and the BOM agrees
with the re-analysis and with the continuous (LP) optimum of the same drive train."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from isodesign.description.robot_file_schema import DrivesNotStatedNotice
from isodesign.dynamics.compiled import evaluate_operational
from isodesign.sizing.catalogue.bom import BOM_COLUMNS
from isodesign.sizing.catalogue.parts import load_actuators
from isodesign.sizing.coefficients import RequirementLevels, requirement_coefficients
from isodesign.sizing.convex.per_joint import ConvexSizing
from isodesign.study.runner import run_study
from isodesign.study.study_file_reader import load_study

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "studies" / "examples" / "ur5_catalogue_drives.yaml"
CATALOGUE = ROOT / "configs" / "catalogues" / "strain_wave_actuators.csv"


def test_example_selection_meets_the_requirements_everywhere(tmp_path):
    study = load_study(EXAMPLE)
    (tmp_path / "sizing.csv").write_text("joint,cost\n1,1\n")  # an earlier convex run's
    result = run_study(study, tmp_path)
    # bom.csv is the selection's table of record; the convex table's columns mean nothing here
    assert not (tmp_path / "sizing.csv").exists() and "sizing" not in result.files
    assert result.sizing.table is None
    assert result.passed and result.sizing.status == "optimal"
    iso = pd.read_csv(tmp_path / "isotropy.csv")
    selected = iso[iso["variant"] == "selected"]
    assert len(selected) == study.configurations.count
    assert (selected["status"] == "ok").all()
    levels = study.spec.sizing.requirements
    # each requirement alone, by the analysis layer (the combined one is checked by the sizing)
    assert (selected["a_iso [m/s^2]"] >= levels.a_iso * (1 - 1e-9)).all()
    assert (selected["b_iso [rad/s^2]"] >= levels.b_iso * (1 - 1e-9)).all()
    assert (selected["e_max [-]"] >= levels.e_max * (1 - 1e-9)).all()
    assert result.sizing.verification.met

    bom = pd.read_csv(tmp_path / "bom.csv", keep_default_na=False)
    assert tuple(bom.columns) == BOM_COLUMNS
    parts = {p.name: p for p in load_actuators(CATALOGUE).parts}
    design = result.sizing.robot
    for joint, row in bom.iterrows():
        part = parts[row["part"]]
        assert row["vendor"] == part.vendor and row["source"] == part.source
        assert row["repeated_peak_torque [N*m]"] == part.repeated_peak_torque
        # the inertia the re-analysed model carries, as the joint sees it
        seen = design.rotor_inertias[joint] * design.gear_ratios[joint] ** 2
        assert row["output_inertia [kg*m^2]"] == pytest.approx(seen, rel=1e-12)
        assert row["output_inertia [kg*m^2]"] == pytest.approx(part.reflected_inertia, rel=1e-15)
    torque, required = bom["repeated_peak_torque [N*m]"], bom["peak_required [N*m]"]
    assert (required <= torque).all()
    np.testing.assert_allclose(bom["peak_margin [-]"], torque / required - 1, atol=1e-8)
    assert (bom["speed_required [rad/s]"] <= bom["max_speed [rad/s]"]).all()
    comparison = pd.read_csv(tmp_path / "sizing_comparison.csv")
    # the convex LP (Clarabel) for the selected drive train gives the continuous optimum
    coefficients = requirement_coefficients(
        evaluate_operational(result.sizing.robot, study.configurations.block(0, 160).q), None
    )
    levels_ = RequirementLevels(levels.a_iso, levels.b_iso, levels.e_max)
    lp = ConvexSizing(coefficients, gear_ratios=result.sizing.robot.gear_ratios).min_cost(levels_)
    assert lp.status == "optimal"
    np.testing.assert_allclose(comparison["continuous_torque [N*m]"], lp.torque_bound, rtol=1e-5)
    np.testing.assert_allclose(comparison["continuous_torque [N*m]"], required, rtol=1e-9)
    manifest = result.sizing.manifest
    assert manifest["total_mass_kg"] == np.sum(bom["mass [kg]"])
    report = (tmp_path / "report.md").read_text()
    assert "analysed as variant `selected`" in report and "total: " in report


def test_the_drives_notice_is_left_out_only_when_the_catalogue_supplies_the_drives(tmp_path):
    """The UR5 file states no drives (UR publishes no rotor inertias): a study that analyses
    them is told so; the catalogue study, whose selection supplies every drive, is not."""

    def notices(path: Path) -> list[str]:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            load_study(path)
        return [str(w.message) for w in caught if issubclass(w.category, DrivesNotStatedNotice)]

    assert notices(EXAMPLE) == []
    data = yaml.safe_load(EXAMPLE.read_text())
    del data["sizing"], data["requirements"]["variants"]
    data["robot"] = str(EXAMPLE.parent / data["robot"])
    plain = tmp_path / "no_catalogue.yaml"
    plain.write_text(yaml.safe_dump(data))
    (notice,) = notices(plain)
    assert "ur5.yaml: joints: not given" in notice
