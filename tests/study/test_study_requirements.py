"""The requirements gate on synthetic per-configuration summaries."""

from __future__ import annotations

import numpy as np
import pytest

from isodesign.study.chunks import STATUSES
from isodesign.study.requirements_gate import check_requirements, format_violations
from isodesign.study.study_file_schema import Requirements

OK, SINGULAR, OVERLOAD, OUT = (
    STATUSES.index(s) for s in ("ok", "singular", "gravity_overload", "out_of_limits")
)


def summary(
    a: list[float], status: list[int], joints: list[int] | None = None
) -> dict[str, np.ndarray]:
    n = len(a)
    values = np.array(a, dtype=float)
    return {
        "a_iso": values,
        "b_iso": values * 10,
        "e_max": np.full(n, np.inf),
        "kappa_Ev": np.linspace(1, 5, n),
        "kappa_Ew": np.ones(n),
        "a_limit_joint": np.array(joints or [2] * n, dtype=np.int16),
        "b_limit_joint": np.ones(n, dtype=np.int16),
        "e_limit_joint": np.zeros(n, dtype=np.int16),
        "status": np.array(status, dtype=np.int8),
    }


def test_min_bound_worst_first_and_out_of_limits_skipped() -> None:
    data = {
        "base": summary(
            [6, 4, np.nan, 1, 0, 9], [OK, OK, SINGULAR, OK, OVERLOAD, OUT], [1, 2, 0, 3, 4, 0]
        )
    }
    data["base"]["a_iso"][5] = -100.0  # out of limits: never checked
    report = check_requirements(Requirements(a_iso={"min": 5.0}), data)
    (verdict,) = report.verdicts
    assert not report.passed
    assert verdict.checked == 5 and verdict.violated == 4
    assert [(v.config_id, v.limit_joint) for v in verdict.worst] == [
        (4, "4"),
        (3, "3"),
        (1, "2"),
        (2, None),
    ]
    assert verdict.extreme == 0.0
    lines = format_violations(report)
    assert lines[0].startswith("requirement a_iso >= 5 m/s^2 violated at 4 of 5")
    assert "config_id 2: a_iso = singular" in lines[-1]


def test_singular_ignore_and_max_bound() -> None:
    data = {"base": summary([6, 7, np.nan], [OK, OK, SINGULAR])}
    report = check_requirements(Requirements(a_iso={"min": 5.0}, singular="ignore"), data)
    assert report.passed and report.verdicts[0].checked == 2
    report = check_requirements(Requirements(kappa_Ev={"max": 2.0}, singular="ignore"), data)
    (verdict,) = report.verdicts
    assert (
        verdict.violated == 1
        and verdict.worst[0].config_id == 1
        and verdict.worst[0].limit_joint is None
    )
    assert verdict.text == "kappa_Ev <= 2"


def test_variant_selection_and_inf_passes() -> None:
    data = {"base": summary([1, 1], [OK, OK]), "strong": summary([9, 9], [OK, OK])}
    assert check_requirements(Requirements(a_iso={"min": 5.0}, variants=["strong"]), data).passed
    assert not check_requirements(Requirements(a_iso={"min": 5.0}), data).passed
    assert check_requirements(Requirements(e_max={"min": 1e6}), data).passed


def test_min_and_max_together() -> None:
    data = {"base": summary([1, 5, 9], [OK, OK, OK])}
    report = check_requirements(Requirements(a_iso={"min": 2.0, "max": 8.0}), data)
    assert [(v.side, v.violated, v.worst[0].config_id) for v in report.verdicts] == [
        ("min", 1, 0),
        ("max", 1, 2),
    ]
    with pytest.raises(ValueError, match=r"min .* is above max"):
        Requirements(a_iso={"min": 8.0, "max": 2.0})


def test_a_missing_sizing_result_fails_with_its_reason_not_a_count() -> None:
    """``base`` passes; ``selected`` is missing (the sizing found no design): the bound fails and
    says why, never ``violated at 0 of N``."""
    data = {"base": summary([9, 9], [OK, OK])}
    why = {"selected": "sizing infeasible: joint 4 is short by 27 N*m"}
    for variants in (["selected"], ["base", "selected"]):
        requirements = Requirements(a_iso={"min": 5.0}, variants=variants)
        report = check_requirements(requirements, data, why)
        (verdict,) = report.verdicts
        assert not report.passed and verdict.violated == 0
        assert verdict.checked == (2 if "base" in variants else 0)
        assert format_violations(report) == [
            "requirement a_iso >= 5 m/s^2 not met: no design was selected, so variant "
            "'selected' was not analysed; sizing infeasible: joint 4 is short by 27 N*m"
        ]
    # a violation elsewhere is listed too, after the missing variant
    data["base"]["a_iso"][1] = 1.0
    lines = format_violations(check_requirements(requirements, data, why))
    assert "no design was selected" in lines[0]
    assert lines[1].startswith("requirement a_iso >= 5 m/s^2 violated at 1 of 2")


def test_violations_name_the_limiting_set_of_actuators_by_its_label() -> None:
    """A redundant arm's summaries store a face's code; a violation names its actuators."""
    labels = ("0", "1+2", "1+3", "2+3")
    data = {"arm": summary([1, 6, 2], [OK, OK, OK], [3, 1, 2])}
    report = check_requirements(Requirements(a_iso={"min": 5.0}), data, labels={"arm": labels})
    (verdict,) = report.verdicts
    assert [(v.config_id, v.limit_joint) for v in verdict.worst] == [(0, "2+3"), (2, "1+3")]
    assert "limiting joint 2+3" in format_violations(report)[1]
