"""Validation of the ``sizing:`` block and of the motor family."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

from isodesign.errors import ConfigError
from isodesign.sizing.nlp.motors import INERTIA_EXPONENT, MAX_MOTOR_SHARE, MotorFamily
from isodesign.sizing.sizing_block import SizingSpec

BASE = {"requirements": {"a_iso": 5.0}}


def _spec(**changes):
    return SizingSpec.model_validate({**BASE, **changes})


def test_issue_example_block_is_valid():
    spec = SizingSpec.model_validate(
        {
            "method": "convex",
            "objective": "min_cost",
            "requirements": {"a_iso": 5.0, "b_iso": 20.0, "e_max": 0.5},
            "cost": [1, 1, 1, 1, 1, 1],
        }
    )
    assert spec.requirements.b_iso == 20.0
    spec.check_dof(6)


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"solver": "gurobi"}, "Extra inputs are not permitted"),
        ({"requirements": {"a_iso": 1.0, "c_iso": 2.0}}, "Extra inputs are not permitted"),
        ({"requirements": {}}, "give at least one positive requirement"),
        ({"requirements": {"a_iso": -1.0}}, "greater than or equal to 0"),
        ({"method": "lp"}, "unknown method 'lp': use 'convex' or 'nlp' or 'catalogue'"),
        ({"objective": "max_scale"}, "objective max_scale needs a budget"),
        ({"budget": {"amount": 1.0}}, "budget is only used by objective max_scale"),
        ({"objective": "max_scale", "budget": {}}, "exactly one of amount or match_scale"),
        (
            {"objective": "max_scale", "budget": {"amount": 1.0, "match_scale": [1.1] * 6}},
            "exactly one of amount or match_scale",
        ),
        ({"objective": "max_scale", "budget": {"match_scale": [0.9] * 6}}, "must be >= 1"),
        (
            {"objective": "max_scale", "budget": {"amount": 1.0, "kind": "money"}},
            "'torque' or 'cost'",
        ),
        ({"objective": "min_mass"}, "objective min_mass needs method nlp"),
        (
            {"method": "nlp", "objective": "min_mass", "nlp": {"motors": {"scaling": False}}},
            "min_mass needs motor scaling",
        ),
        (
            {"method": "nlp", "objective": "max_scale", "budget": {"amount": 1.0}},
            "method nlp supports objectives min_cost and min_mass",
        ),
        ({"shared_motors": [[4]]}, "needs at least two joints"),
        ({"shared_motors": [[0, 1]]}, "numbered from 1"),
        ({"shared_motors": [[1, 2], [2, 3]]}, r"joint\(s\) \[2\] in two shared_motors groups"),
        ({"cost": [1, -1, 1, 1, 1, 1]}, "greater than 0"),
        ({"caps": [0, None, None, None, None, None]}, "greater than 0"),
        ({"velocity_weights": [1, 1, 1]}, "at least 6 items"),
        ({"pareto": {"scales": []}}, "at least 1 item"),
        ({"nlp": {"gear_ratio_range": [2.0, 1.0]}}, "gear_ratio_range lower factor 2.0 is above"),
        ({"nlp": {"motor_torque_range": [2.0, 1.0]}}, "motor_torque_range lower factor"),
        ({"nlp": {"motors": {"mass_exponent": -1}}}, "greater than or equal to 0"),
        ({"nlp": {"tolerance": 0}}, "greater than 0"),
        ({"binding_tolerance": 2.0}, "less than 1"),
    ],
)
def test_invalid_blocks_are_rejected(changes, match):
    with pytest.raises(ValidationError, match=match):
        _spec(**changes)


@pytest.mark.parametrize(
    ("changes", "key", "match"),
    [
        ({"cost": [1, 1, 1]}, "sizing.cost", "has 3 entries but the robot has 6 joints"),
        ({"caps": [10.0] * 7}, "sizing.caps", "has 7 entries"),
        ({"lower_bounds": [1.0] * 5}, "sizing.lower_bounds", "has 5 entries"),
        (
            {"objective": "max_scale", "budget": {"match_scale": [1.1] * 5}},
            "sizing.budget.match_scale",
            "has 5 entries",
        ),
        ({"shared_motors": [[5, 7]]}, "sizing.shared_motors.1", "joint 7 does not exist"),
        ({"nlp": {"motor_speed_max": [100.0, 100.0]}}, "sizing.nlp.motor_speed_max", "has 2"),
        (
            {"caps": [10.0] * 6, "lower_bounds": [20.0, None, None, None, None, None]},
            "sizing.lower_bounds",
            "lower bound 20.0 N\\*m of joint 1 is above its cap 10.0 N\\*m",
        ),
    ],
)
def test_joint_lists_are_checked_against_the_robot(changes, key, match):
    with pytest.raises(ConfigError, match=match) as error:
        _spec(**changes).check_dof(6)
    assert error.value.key == key
    assert key in str(error.value)


def test_motor_family_laws_are_anchored_and_documented_defaults():
    family = MotorFamily()
    nominal_torque, nominal_inertia = np.array([1.5, 0.3]), np.array([3e-4, 3.5e-5])
    np.testing.assert_allclose(
        family.rotor_inertia(nominal_torque, nominal_torque, nominal_inertia), nominal_inertia
    )
    doubled = family.rotor_inertia(2 * nominal_torque, nominal_torque, nominal_inertia)
    np.testing.assert_allclose(doubled, nominal_inertia * 2**INERTIA_EXPONENT, rtol=1e-14)
    np.testing.assert_allclose(family.added_mass(nominal_torque, nominal_torque), 0.0, atol=1e-15)
    still = MotorFamily(scaling=False)
    np.testing.assert_allclose(
        still.rotor_inertia(5 * nominal_torque, nominal_torque, nominal_inertia), nominal_inertia
    )
    np.testing.assert_allclose(
        still.added_mass(5 * nominal_torque, nominal_torque), 0.0, atol=1e-15
    )
    # A lighter motor may take at most MAX_MOTOR_SHARE of its carrying link's mass away.
    link_mass = np.array([0.34, 10.0])
    smallest = family.smallest_torque(nominal_torque, link_mass)
    removed = -family.added_mass(smallest, nominal_torque)
    assert removed[0] == pytest.approx(MAX_MOTOR_SHARE * link_mass[0], rel=1e-12)
    assert smallest[1] == 0.0
