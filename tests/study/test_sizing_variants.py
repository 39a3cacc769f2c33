"""A sizing block that covers the variants it names: one design meeting every tool and payload."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from study_support import write_study

from isodesign.cli.app import main
from isodesign.description import load_robot
from isodesign.description.robot import Payload
from isodesign.errors import ConfigError
from isodesign.reference.pinocchio_terms import operational_terms_pinocchio
from isodesign.sizing.run import size_design
from isodesign.sizing.sizing_block import SizingSpec
from isodesign.study import load_study, run_study

pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality")

TOOL = [0.0, 0.0, 0.1524]
Q_DEG = [[0, -45, 150, 0, 45, 0], [10, -20, 100, 30, -60, 10]]
REQUIREMENTS = {"a_iso": 2.0, "b_iso": 5.0, "e_max": 0.5}
STUDY = {
    "name": "sizing_variants",
    "robot": "puma560",
    "variants": {
        "wrist": {"tool": [0, 0, 0]},
        "tool": {"tool": TOOL},
        "held": {"tool": TOOL, "payload": {"mass": 2.0}},
        "tool_plus15": {"tool": TOOL, "scale": [1, 1.15, 1.15, 1, 1, 1]},
    },
    "configurations": {"kind": "list", "units": "deg", "values": Q_DEG},
    "analyses": ["isotropy"],
}


def _sizing(**extra: object) -> dict[str, object]:
    return {"method": "convex", "objective": "min_cost", "requirements": REQUIREMENTS, **extra}


def _direct_bounds(robot) -> np.ndarray:
    """The min_cost bounds of one robot alone, sized directly."""
    spec = SizingSpec(**_sizing())  # type: ignore[arg-type]
    result = size_design(spec, robot, np.radians(Q_DEG))
    assert result.found, result.message
    return result.torque_bound


def test_a_sizing_covers_the_variants_it_names(tmp_path: Path) -> None:
    """Per-joint rows, no caps nor shared motors: the cheapest design meeting both variants
    has, per joint, the larger of the two variants' own least bounds."""
    path = write_study(tmp_path, STUDY, sizing=_sizing(variants=["tool", "held"]))
    result = run_study(load_study(path), tmp_path / "out")
    robot = load_robot("puma560").with_tool(np.array(TOOL))
    expected = np.maximum(
        _direct_bounds(robot), _direct_bounds(robot.with_payload(Payload(2.0, np.zeros((3, 3)))))
    )
    assert result.sizing is not None and result.sizing.found
    np.testing.assert_allclose(result.sizing.torque_bound, expected, rtol=1e-6)
    wrist = _direct_bounds(load_robot("puma560"))
    assert not np.allclose(result.sizing.torque_bound, wrist, rtol=1e-3)
    manifest = json.loads((tmp_path / "out" / "run.json").read_text())["sizing"]
    assert manifest["sized_for"]["variants"] == ["tool", "held"]
    report = (tmp_path / "out" / "report.md").read_text()
    assert "sized for variants `tool` (tool [0, 0, 0.1524] m, payload 0 kg)" in report
    assert "`held` (tool [0, 0, 0.1524] m, payload 2 kg)" in report
    table = pd.read_csv(tmp_path / "out" / "sizing.csv")
    assert set(table["sized_for"]) == {"tool;held"}


def test_without_variants_the_outputs_say_the_study_robot_was_sized(tmp_path: Path) -> None:
    path = write_study(tmp_path, STUDY, sizing=_sizing())
    result = run_study(load_study(path), tmp_path / "out")
    assert result.sizing is not None and result.sizing.found
    np.testing.assert_allclose(
        result.sizing.torque_bound, _direct_bounds(load_robot("puma560")), rtol=1e-6
    )
    report = (tmp_path / "out" / "report.md").read_text()
    assert "sized for the study's tool [0, 0, 0] m and payload 0 kg" in report
    manifest = json.loads((tmp_path / "out" / "run.json").read_text())["sizing"]
    assert manifest["sized_for"]["variants"] is None


@pytest.mark.parametrize(
    ("names", "wrong"),
    [(["tool_plus15"], "scales the torque bounds"), (["tool", "nope"], "unknown variant")],
)
def test_a_variant_that_is_another_design_is_refused(
    tmp_path: Path, names: list[str], wrong: str
) -> None:
    path = write_study(tmp_path, STUDY, sizing=_sizing(variants=names))
    with pytest.raises(ConfigError, match=wrong) as error:
        load_study(path)
    assert error.value.key is not None and error.value.key.startswith("sizing.variants")


README_LIKE = {
    "name": "readme_like",
    "robot": "puma560",
    "variants": {
        "wrist": {"scale": [1] * 6, "tool": [0, 0, 0]},
        "tool": {"scale": [1] * 6, "tool": TOOL},
    },
    "configurations": {"kind": "list", "units": "deg", "values": Q_DEG},
    "analyses": ["isotropy"],
    "output": {"plots": False},
}
"""The README's study shape: the study-level tool at the wrist, the variants' at 0.1524 m."""


def _use_at_the_tool(robot) -> float:
    """The design re-analysed with pinocchio at the variants' tool: the largest share of a
    joint's bound that gravity plus the row maxima over the balls |vdot| <= a, |wdot| <= b,
    |theta| <= e (they add) takes at any configuration (at most 1: requirements met)."""
    tooled = robot.with_tool(np.array(TOOL))
    terms = operational_terms_pinocchio(tooled, np.radians(Q_DEG))
    a, b, e = REQUIREMENTS["a_iso"], REQUIREMENTS["b_iso"], REQUIREMENTS["e_max"]
    accel = a * np.linalg.norm(terms.reflected[..., :3], axis=-1)
    accel += b * np.linalg.norm(terms.reflected[..., 3:], axis=-1)
    eigenvalues = np.linalg.eigvalsh(terms.velocity_forms)
    highest = terms.gravity + accel + e**2 * np.maximum(eigenvalues[..., -1], 0.0)
    lowest = terms.gravity - accel + e**2 * np.minimum(eigenvalues[..., 0], 0.0)
    return float(max(np.max(highest / tooled.torque_upper), np.max(lowest / tooled.torque_lower)))


def test_a_readme_like_sizing_meets_the_requirement_at_the_variants_tool(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Sized for the variant ``tool``, the design meets the requirements at 0.1524 m when
    re-analysed; the study-level sizing (what ran before) does not, and the terminal says
    which tool each sized."""
    (tmp_path / "covered").mkdir()
    (tmp_path / "study").mkdir()
    covered = write_study(tmp_path / "covered", README_LIKE, sizing=_sizing(variants=["tool"]))
    assert main(["run", str(covered), "--out", str(tmp_path / "covered_out")]) == 0
    terminal = capsys.readouterr().out
    assert "sized for variants `tool` (tool [0, 0, 0.1524] m, payload 0 kg)" in terminal
    covering = run_study(load_study(covered), tmp_path / "again")
    assert covering.sizing is not None and covering.sizing.robot is not None
    assert 1 - 1e-4 < _use_at_the_tool(covering.sizing.robot) <= 1 + 1e-6

    study_level = write_study(tmp_path / "study", README_LIKE, sizing=_sizing())
    assert main(["run", str(study_level), "--out", str(tmp_path / "study_out")]) == 0
    assert "sized for the study's tool [0, 0, 0] m" in capsys.readouterr().out
    wrist = run_study(load_study(study_level), tmp_path / "wrist")
    assert wrist.sizing is not None and wrist.sizing.robot is not None
    assert _use_at_the_tool(wrist.sizing.robot) > 1.01
