"""The LP on candidate rows (per-joint envelope, violated rows added back) is the full LP."""

from __future__ import annotations

from unittest import mock

import cvxpy as cp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from isodesign.sizing.candidate_rows import RowSet, envelope_rows, lines
from isodesign.sizing.coefficients import RequirementCoefficients, RequirementLevels
from isodesign.sizing.convex.per_joint import ConvexSizing

AGREEMENT = 1e-6


def random_coefficients(rng: np.random.Generator, count: int, dof: int) -> RequirementCoefficients:
    def spread(*shape: int) -> np.ndarray:
        return 10.0 ** rng.uniform(-2, 2, size=shape)

    return RequirementCoefficients(
        q=np.zeros((count, dof)),
        linear=spread(count, dof),
        angular=spread(count, dof),
        velocity_upper=spread(count, dof) * (rng.random((count, dof)) < 0.8),
        velocity_lower=spread(count, dof) * (rng.random((count, dof)) < 0.8),
        gravity=spread(count, dof) * rng.choice([-1.0, 1.0], size=(count, dof)),
        singular=np.zeros(count, dtype=bool),
    )


def full_lp(c, levels, *, gears, cost, caps, lower, groups, budget=None, baseline=None):
    """Every row, written the straightforward way: (status, objective, bounds)."""
    n = c.dof
    tau = cp.Variable(n)
    t = cp.Variable(nonneg=True)
    scale = t if budget is not None else 1.0
    constraints = [tau >= lower]
    for k in range(c.count):
        constraints += [
            tau >= c.gravity[k] + scale * c.dynamic_upper(levels)[k],
            tau >= -c.gravity[k] + scale * c.dynamic_lower(levels)[k],
        ]
    capped = np.isfinite(caps)
    if capped.any():
        constraints.append(tau[np.flatnonzero(capped)] <= caps[capped])
    for group in groups:
        for other in group[1:]:
            constraints.append(tau[other] / gears[other] == tau[group[0]] / gears[group[0]])
    if budget is None:
        problem = cp.Problem(cp.Minimize(cost @ tau), constraints)
    else:
        constraints += [tau >= baseline, cp.sum(tau - baseline) <= budget]
        problem = cp.Problem(cp.Maximize(t), constraints)
    problem.solve(solver=cp.CLARABEL)
    value = None if problem.value is None else float(problem.value)
    return problem.status, value, tau.value


@settings(max_examples=40, derandomize=True, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    count=st.integers(1, 60),
    dof=st.integers(2, 6),
    a=st.floats(0.0, 5.0),
    b=st.floats(0.0, 5.0),
    e=st.floats(0.0, 2.0),
    capped=st.booleans(),
    shared=st.booleans(),
    budget_form=st.booleans(),
    without_envelope=st.booleans(),
)
def test_candidate_rows_give_the_full_lp_optimum(
    seed, count, dof, a, b, e, capped, shared, budget_form, without_envelope
):
    """``without_envelope``: start from no rows at all, so only the added-back violated rows
    make the answer (the loop alone is exact)."""
    if without_envelope:
        with mock.patch(
            "isodesign.sizing.convex.per_joint.envelope_rows", lambda *_: RowSet.empty()
        ):
            _compare(seed, count, dof, a, b, e, capped, shared, budget_form)
    else:
        _compare(seed, count, dof, a, b, e, capped, shared, budget_form)


def _compare(seed, count, dof, a, b, e, capped, shared, budget_form):
    if a == b == e == 0:
        a = 1.0
    rng = np.random.default_rng(seed)
    c = random_coefficients(rng, count, dof)
    levels = RequirementLevels(a, b, e)
    gears = 10.0 ** rng.uniform(0, 2, dof)
    cost = 10.0 ** rng.uniform(-1, 1, dof)
    need = np.max(c.required_symmetric(levels), axis=0)
    caps = np.where(rng.random(dof) < 0.5, need * rng.uniform(0.7, 2.0, dof), np.inf)
    caps = caps if capped else np.full(dof, np.inf)
    lower = np.where(rng.random(dof) < 0.3, need * rng.uniform(0.5, 1.5, dof), 0.0)
    groups = ((0, 1),) if shared else ()
    baseline = need * rng.uniform(0.2, 1.2, dof)
    sizing = ConvexSizing(
        c,
        gear_ratios=gears,
        cost=cost,
        caps=caps,
        lower_bounds=lower,
        shared_motors=groups,
        baseline=baseline,
    )
    # a different direction first: its envelope need not cover the one checked, so the
    # violated rows must be added back
    sizing.lp_min_cost(RequirementLevels(b + 1.0, 0.0, 0.0))
    common = {"gears": gears, "cost": cost, "caps": caps, "lower": lower, "groups": groups}
    if budget_form:
        budget = float(np.sum(need)) * rng.uniform(0.0, 1.0)
        mine = sizing.max_scale(levels, budget)
        status, value, _ = full_lp(c, levels, budget=budget, baseline=baseline, **common)
        found = mine.objective
    else:
        lp = sizing.lp_min_cost(levels)
        mine = sizing.min_cost(levels)
        status, value, _ = full_lp(c, levels, **common)
        found = mine.objective
        if mine.found:
            assert lp.status == "optimal" and "fallback" not in lp.details, lp.message
            assert lp.objective == pytest.approx(value, rel=AGREEMENT, abs=1e-9)
        else:
            assert lp.status == mine.status
    if status in (cp.INFEASIBLE, cp.INFEASIBLE_INACCURATE):
        assert mine.status == "infeasible", mine.message
        return
    assert status == cp.OPTIMAL
    assert mine.status == "optimal", mine.message
    assert found == pytest.approx(value, rel=AGREEMENT, abs=1e-9)
    assert len(sizing.rows) <= 2 * count * dof


def test_the_envelope_keeps_every_row_that_can_be_the_largest():
    """Exhaustively over scales: the largest row at any t >= 0 is a candidate."""
    rng = np.random.default_rng(7)
    c = random_coefficients(rng, 400, 4)
    levels = RequirementLevels(1.0, 2.0, 0.5)
    rows = envelope_rows(c, levels)
    chosen = set(zip(rows.face.tolist(), rows.config.tolist(), rows.joint.tolist(), strict=True))
    intercept, slope = lines(c, levels)
    for t in np.concatenate([[0.0], np.geomspace(1e-4, 1e4, 400)]):
        value = intercept + t * slope
        for joint in range(c.dof):
            face, config = np.unravel_index(np.argmax(value[:, :, joint]), value.shape[:2])
            assert (int(face), int(config), joint) in chosen
    assert len(rows) < 0.1 * 2 * c.count * c.dof
