"""Shortfall messages name the configuration by its config_id, give its joint values and say
which term of the requirement (acceleration, speed, gravity) drives it; the figures they
print are recomputed with pinocchio."""

from __future__ import annotations

import re

import numpy as np
import pytest
from catalogue.catalogue_support import HEADER, joint_speeds_pinocchio, write_catalogue
from conftest import regular_configurations

from isodesign.reference.pinocchio_terms import operational_terms_pinocchio
from isodesign.sizing.outcome.shortfall import with_joint_values
from isodesign.sizing.run import size_design
from isodesign.sizing.sizing_block import SizingSpec

IDS_FROM = 100
"""Config ids start here, so a row index printed instead of an id shows."""
WHERE = re.compile(r"configuration (\d+) \(q = \[([^\]]*)\] deg\)")
TERMS = re.compile(
    r"driven by (\w+) \(acceleration ([-\d.e+]+) \+ speed ([-\d.e+]+) \+ gravity ([-\d.e+]+) N\*m\)"
)


@pytest.fixture(scope="module")
def q(puma):
    return regular_configurations(puma, 12, seed=5)


def _ids(q: np.ndarray) -> np.ndarray:
    return IDS_FROM + np.arange(q.shape[0])


def _named_row(message: str, q: np.ndarray) -> int:
    """The row the message names, its printed joint values checked against it."""
    where = WHERE.search(message)
    assert where is not None, message
    row = int(where.group(1)) - IDS_FROM
    printed = np.array([float(v) for v in where.group(2).split(",")])
    np.testing.assert_allclose(printed, np.degrees(q[row]), rtol=1e-3, atol=1e-2)
    return row


def _pinocchio_terms(robot, q_row, joint: int, levels: dict[str, float]) -> np.ndarray:
    """(acceleration, speed, gravity) of the binding face of ``joint`` (0-based), pinocchio."""
    terms = operational_terms_pinocchio(robot, q_row[None])
    reflected, gravity = terms.reflected[0, joint], float(terms.gravity[0, joint])
    acceleration = levels["a_iso"] * np.linalg.norm(reflected[:3])
    acceleration += levels["b_iso"] * np.linalg.norm(reflected[3:])
    lowest, *_, highest = np.linalg.eigvalsh(terms.velocity_forms[0, joint])
    e2 = levels["e_max"] ** 2
    upper = (acceleration, e2 * max(highest, 0.0), gravity)
    lower = (acceleration, e2 * max(-lowest, 0.0), -gravity)
    return np.array(upper if sum(upper) >= sum(lower) else lower)


@pytest.mark.parametrize(
    ("joint", "levels", "driving"),
    [
        (2, {"a_iso": 0.05, "b_iso": 0.05, "e_max": 0.05}, "gravity"),
        (2, {"a_iso": 20.0, "b_iso": 5.0, "e_max": 0.1}, "acceleration"),
        (5, {"a_iso": 0.05, "b_iso": 0.05, "e_max": 4.0}, "speed"),
    ],
)
def test_a_cap_shortfall_names_configuration_angles_and_driving_term(
    puma, q, joint, levels, driving
):
    caps: list[float | None] = [None] * 6
    caps[joint - 1] = 1.0
    spec = SizingSpec.model_validate({"requirements": levels, "caps": caps})
    result = size_design(spec, puma, q, config_ids=_ids(q))
    assert result.status == "infeasible" and result.limiting_joint == joint, result.message
    row = _named_row(result.message, q)
    assert result.limiting_config == IDS_FROM + row
    found = TERMS.search(result.message)
    assert found is not None and found.group(1) == driving, result.message
    printed = np.array([float(v) for v in found.groups()[1:]])
    expected = _pinocchio_terms(puma, q[row], joint - 1, levels)
    np.testing.assert_allclose(printed, expected, rtol=2e-3, atol=1e-3 * expected.sum())
    need = float(re.search(r"needs ([\d.e+]+) N\*m", result.message).group(1))
    assert need == pytest.approx(expected.sum(), rel=1e-4)
    assert ["acceleration", "speed", "gravity"][int(np.argmax(expected))] == driving


def test_a_singular_configuration_is_named_with_its_angles(puma, q):
    singular = q.copy()
    singular[4, 4] = 0.0  # the PUMA's wrist singularity
    spec = SizingSpec.model_validate({"requirements": {"a_iso": 1.0}})
    result = size_design(spec, puma, singular, config_ids=_ids(q))
    assert result.status == "infeasible"
    assert _named_row(result.message, singular) == 4
    assert "kinematically singular" in result.message


def _slow_catalogue(path, puma, q, speed_factor: float):
    """One part per joint, far stronger than needed; joint 3's runs at ``speed_factor`` of
    the joint speed the requirement asks."""
    speeds = joint_speeds_pinocchio(puma, q, 0.5)
    rows = []
    for j in range(6):
        limit = speeds[j] * (speed_factor if j == 2 else 3.0)
        ratio = abs(float(puma.gear_ratios[j]))
        rows.append(
            [
                f"J{j + 1}",
                "test",
                5000.0,
                2500.0,
                limit,
                ratio,
                1e-5,
                1.0,
                1.0,
                "seeded for the test",
            ]
        )
    return write_catalogue(path, rows, HEADER), {j + 1: [f"J{j + 1}"] for j in range(6)}


@pytest.mark.filterwarnings("ignore:.*rpm at the motor")
def test_a_catalogue_speed_shortfall_names_where_the_speed_is_asked(puma, q, tmp_path):
    path, allowed = _slow_catalogue(tmp_path / "slow.csv", puma, q, speed_factor=0.8)
    levels = {"a_iso": 0.5, "b_iso": 0.5, "e_max": 0.5}
    spec = SizingSpec.model_validate(
        {"method": "catalogue", "catalogue": str(path), "requirements": levels,
         "allowed": allowed, "motors_in_links": True}
    )  # fmt: skip
    result = size_design(spec, puma, q, config_ids=_ids(q))
    assert result.status == "infeasible" and result.limiting_joint == 3, result.message
    assert "driven by speed" in result.message
    row = _named_row(result.message, q)
    asked = float(re.search(r"operational speed needs ([\d.e+]+) rad/s", result.message).group(1))
    # the named configuration is where joint 3's speed is asked (pinocchio's J^-1)
    at_row = joint_speeds_pinocchio(puma, q[[row]], levels["e_max"])[2]
    assert asked == pytest.approx(at_row, rel=1e-3)
    assert asked == pytest.approx(joint_speeds_pinocchio(puma, q, levels["e_max"])[2], rel=1e-3)


def test_every_configuration_a_message_names_gets_its_joint_values_once():
    known = {3: "[0, 33, -24, 0, 87, 0] deg", 7: "[1, 2, 3, 4, 5, 6] deg"}
    message = "misses at configuration 3 and configuration 7, then configuration 3; configuration 9"
    out = with_joint_values(message, known.get)
    assert out == (
        "misses at configuration 3 (q = [0, 33, -24, 0, 87, 0] deg) and configuration 7 "
        "(q = [1, 2, 3, 4, 5, 6] deg), then configuration 3; configuration 9"
    )
    assert with_joint_values(out, known.get) == out
    assert with_joint_values("configuration 3.5 m", known.get) == "configuration 3.5 m"
