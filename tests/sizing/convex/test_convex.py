"""Convex sizing: closed form, re-analysis, infeasibility, shared motors, budget form, DPP."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from isodesign.dynamics.compiled import evaluate_operational
from isodesign.dynamics.terms import OperationalTerms
from isodesign.errors import ConfigError
from isodesign.sizing.coefficients import RequirementLevels, requirement_coefficients
from isodesign.sizing.convex.per_joint import ConvexSizing
from isodesign.sizing.design import sized_robot
from isodesign.sizing.outcome.comparison import achievable_scale
from isodesign.sizing.outcome.verify import verify_design

CLOSED_FORM_TOLERANCE = 1e-6
"""Relative agreement of the LP optimum with the closed form."""
VERIFY_TOLERANCE = 1e-6
"""Relative tolerance of the re-analysis."""
BINDING_TOLERANCE = 1e-6
"""Relative margin under which a configuration counts as binding."""
ZERO_TORQUE = 1e-9
"""Absolute tolerance [N*m] for bounds whose requirement is zero (no gravity, no demand)."""
LEVELS = RequirementLevels(a=5.0, b=20.0, e=0.5)


@pytest.fixture(scope="module")
def coefficients(puma, puma_q):
    return requirement_coefficients(evaluate_operational(puma, puma_q))


@pytest.fixture(scope="module")
def sizing(puma, coefficients):
    return ConvexSizing(coefficients, gear_ratios=puma.gear_ratios, baseline=puma.torque_upper)


def test_min_cost_equals_closed_form(sizing, coefficients):
    """The closed form ``min_cost`` returns is the optimum of the LP cvxpy and Clarabel solve."""
    expected = np.max(coefficients.required_symmetric(LEVELS), axis=0)
    np.testing.assert_allclose(sizing.closed_form(LEVELS), expected, rtol=1e-15)
    closed = sizing.min_cost(LEVELS)
    assert closed.status == "optimal" and closed.details["lp_rows"] == 0
    np.testing.assert_array_equal(closed.torque_bound, sizing.closed_form(LEVELS))
    solution = sizing.lp_min_cost(LEVELS)
    assert solution.status == "optimal" and "fallback" not in solution.details
    assert solution.iterations > 0
    np.testing.assert_allclose(
        solution.torque_bound, expected, rtol=CLOSED_FORM_TOLERANCE, atol=ZERO_TORQUE
    )
    assert solution.objective == pytest.approx(expected.sum(), rel=CLOSED_FORM_TOLERANCE)
    assert closed.objective == pytest.approx(solution.objective, rel=CLOSED_FORM_TOLERANCE)


@pytest.mark.parametrize(
    ("levels", "metric"),
    [
        (RequirementLevels(a=6.0), "a_iso"),
        (RequirementLevels(b=30.0), "b_iso"),
        (RequirementLevels(e=1.2), "e_max"),
    ],
)
def test_single_requirement_is_met_exactly_by_reanalysis(puma, puma_q, sizing, levels, metric):
    """Sized for a alone, the worst configuration's a_iso (analysis layer) is exactly a."""
    solution = sizing.min_cost(levels)
    design = sized_robot(puma, torque_bound=solution.torque_bound)
    check = verify_design(design, puma_q, levels)
    assert check.met
    required = {"a_iso": levels.a, "b_iso": levels.b, "e_max": levels.e}[metric]
    worst = np.min(getattr(check, metric))
    assert worst == pytest.approx(required, rel=VERIFY_TOLERANCE)


def test_combined_design_verified_and_every_joint_binds(puma, puma_q, sizing):
    solution = sizing.min_cost(LEVELS)
    check = verify_design(sized_robot(puma, torque_bound=solution.torque_bound), puma_q, LEVELS)
    assert check.met
    assert check.worst_margin >= -VERIFY_TOLERANCE
    binding = np.sum(check.margin <= BINDING_TOLERANCE, axis=0)
    assert np.all(binding >= 1)
    # Slightly below the optimum, some requirement fails: the design is tight.
    tight = sized_robot(puma, torque_bound=solution.torque_bound * (1 - 1e-4))
    assert not verify_design(tight, puma_q, LEVELS).met


def test_caps_too_low_name_joint_and_configuration(puma, coefficients):
    required = coefficients.required_symmetric(LEVELS)
    caps = np.full(6, np.inf)
    caps[2] = 0.9 * required[:, 2].max()
    sizing = ConvexSizing(coefficients, gear_ratios=puma.gear_ratios, caps=caps)
    solution = sizing.min_cost(LEVELS)
    assert solution.status == "infeasible"
    assert solution.limiting_joint == 3
    assert solution.limiting_config == int(np.argmax(required[:, 2]))
    assert "joint 3" in solution.message and "cap" in solution.message
    assert np.all(np.isnan(solution.torque_bound))


def test_singular_configuration_is_infeasible_not_a_crash(puma, puma_q):
    q = np.vstack([puma_q[:5], [0.0, -0.3, 0.5, 0.0, 0.0, 0.0]])  # q5 = 0: wrist singularity
    op = evaluate_operational(puma, q)
    assert op.singular[5]
    sizing = ConvexSizing(requirement_coefficients(op), gear_ratios=puma.gear_ratios)
    solution = sizing.min_cost(LEVELS)
    assert solution.status == "infeasible"
    assert solution.limiting_config == 5
    assert "singular" in solution.message


def test_singular_terms_with_nan_do_not_leak(puma, puma_q):
    op = evaluate_operational(puma, puma_q[:3])
    nan = OperationalTerms(
        q=op.q,
        reflected=op.reflected.copy(),
        gravity=op.gravity.copy(),
        velocity_forms=op.velocity_forms.copy(),
        jacobian_conditioning=op.jacobian_conditioning,
        singular=np.array([False, True, False]),
    )
    coefficients = requirement_coefficients(nan)
    solution = ConvexSizing(coefficients, gear_ratios=puma.gear_ratios).max_scale
    with pytest.raises(ConfigError, match="baseline"):
        solution(LEVELS, 1.0)


def test_shared_motor_constraint(puma, coefficients):
    groups = ((3, 4, 5),)
    sizing = ConvexSizing(coefficients, gear_ratios=puma.gear_ratios, shared_motors=groups)
    solution = sizing.min_cost(LEVELS)
    assert solution.status == "optimal"
    motor = solution.torque_bound[3:] / np.abs(puma.gear_ratios[3:])
    np.testing.assert_allclose(motor, motor[0], rtol=CLOSED_FORM_TOLERANCE)
    np.testing.assert_allclose(
        solution.torque_bound, sizing.closed_form(LEVELS), rtol=CLOSED_FORM_TOLERANCE
    )
    free = np.max(coefficients.required_symmetric(LEVELS), axis=0)
    assert np.all(solution.torque_bound >= free * (1 - CLOSED_FORM_TOLERANCE))
    # A cap on a shared joint below what its partner's requirement imposes: infeasible, named.
    caps = np.full(6, np.inf)
    driver = 3 + int(np.argmax(free[3:] / np.abs(puma.gear_ratios[3:])))
    other = next(j for j in (3, 4, 5) if j != driver)
    caps[other] = 0.99 * solution.torque_bound[other]
    capped = ConvexSizing(
        coefficients, gear_ratios=puma.gear_ratios, shared_motors=groups, caps=caps
    )
    result = capped.min_cost(LEVELS)
    if free[other] < caps[other]:
        assert result.status == "infeasible"
        assert result.limiting_joint == other + 1
        assert f"shared with joint {driver + 1}" in result.message


def test_lower_bounds_hold_and_mark_the_joint(puma, coefficients):
    free = np.max(coefficients.required_symmetric(LEVELS), axis=0)
    lower = np.zeros(6)
    lower[0] = 2.0 * free[0]
    solution = ConvexSizing(
        coefficients, gear_ratios=puma.gear_ratios, lower_bounds=lower
    ).min_cost(LEVELS)
    assert solution.torque_bound[0] == pytest.approx(lower[0], rel=CLOSED_FORM_TOLERANCE)
    np.testing.assert_allclose(solution.torque_bound[1:], free[1:], rtol=CLOSED_FORM_TOLERANCE)


def test_budget_spent_exactly_and_scale_confirmed(puma, puma_q, sizing):
    baseline = puma.torque_upper
    paper = baseline * np.array([1, 1.15, 1.15, 1, 1, 1])
    budget = float(np.sum(paper - baseline))
    solution = sizing.max_scale(LEVELS, budget)
    assert solution.status == "optimal"
    assert np.sum(solution.torque_bound - baseline) == pytest.approx(budget, rel=1e-7)
    assert np.all(solution.torque_bound >= baseline * (1 - 1e-9))
    design = sized_robot(puma, torque_bound=solution.torque_bound)
    confirmed = achievable_scale(design, puma_q, LEVELS)
    assert confirmed == pytest.approx(solution.scale, rel=VERIFY_TOLERANCE)
    assert verify_design(design, puma_q, solution.levels).met
    # The paper's allocation of the same budget cannot do better than the optimum.
    paper_scale = achievable_scale(puma.with_torque_scale([1, 1.15, 1.15, 1, 1, 1]), puma_q, LEVELS)
    assert paper_scale <= solution.scale * (1 + VERIFY_TOLERANCE)
    # Re-solving with a new budget (a DPP parameter) reuses the built problem.
    problems = dict(sizing._max_scale)
    larger = sizing.max_scale(LEVELS, 2 * budget)
    assert sizing._max_scale.keys() == problems.keys()
    assert larger.scale > solution.scale


def test_budget_by_cost(puma, coefficients):
    cost = np.array([1.0, 2.0, 2.0, 5.0, 5.0, 5.0])
    sizing = ConvexSizing(coefficients, gear_ratios=puma.gear_ratios, baseline=puma.torque_upper)
    solution = sizing.max_scale(LEVELS, 30.0, cost)
    assert cost @ (solution.torque_bound - puma.torque_upper) == pytest.approx(30.0, rel=1e-7)


def test_pareto_sweep_is_dpp_and_monotone(sizing, coefficients):
    table = sizing.pareto(LEVELS, [0.25, 0.5, 1.0, 2.0, 4.0])
    assert list(table["status"]) == ["optimal"] * 5
    assert np.all(np.diff(table["cost"].to_numpy()) > 0)
    for _, row in table.iterrows():
        lp = sizing.lp_min_cost(LEVELS.scaled(row["scale [-]"]))
        assert "fallback" not in lp.details
        assert row["cost"] == pytest.approx(lp.objective, rel=CLOSED_FORM_TOLERANCE)
        expected = np.max(coefficients.required_symmetric(LEVELS.scaled(row["scale [-]"])), axis=0)
        assert row["cost"] == pytest.approx(expected.sum(), rel=1e-12)
    problem, _, _ = sizing._min_cost
    assert problem.is_dpp()


@settings(max_examples=12, derandomize=True, deadline=None)
@given(
    a=st.floats(0.0, 20.0),
    b=st.floats(0.0, 80.0),
    e=st.floats(0.0, 3.0),
    cost=st.lists(st.floats(0.1, 10.0), min_size=6, max_size=6),
)
def test_min_cost_is_the_closed_form_for_any_levels_and_costs(puma, coefficients, a, b, e, cost):
    """Without coupling, every positive cost gives the per-joint maximum requirement: the LP
    (cvxpy + Clarabel) reaches the closed form ``min_cost`` returns."""
    levels = RequirementLevels(a=a, b=b, e=e)
    sizing = ConvexSizing(
        coefficients, gear_ratios=puma.gear_ratios, cost=np.array(cost), baseline=puma.torque_upper
    )
    solution = sizing.lp_min_cost(levels)
    assert solution.status == "optimal" and "fallback" not in solution.details
    assert sizing.min_cost(levels).objective == pytest.approx(
        solution.objective, rel=CLOSED_FORM_TOLERANCE, abs=ZERO_TORQUE
    )
    expected = np.max(coefficients.required_symmetric(levels), axis=0)
    np.testing.assert_allclose(
        solution.torque_bound, expected, rtol=CLOSED_FORM_TOLERANCE, atol=ZERO_TORQUE
    )
