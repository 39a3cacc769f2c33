"""The ``convex`` sizing method: fixed inertias, the torque bounds of an LP (cvxpy + Clarabel).

Its objectives (registered in :mod:`isodesign.sizing.objectives`): :func:`min_cost` and
:func:`max_scale`; ``pareto`` re-solves ``min_cost`` at scaled requirements.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

import numpy as np

from isodesign.sizing.coefficients import (
    requirement_coefficients,
    sizing_faces,
    stacked_coefficients,
    with_wrench,
)
from isodesign.sizing.contracts import ConvexObjective
from isodesign.sizing.convex.linear_sizing import LinearSizing
from isodesign.sizing.convex.per_joint import ConvexSizing
from isodesign.sizing.objectives import objective_form
from isodesign.sizing.outcome.result import SizingResult
from isodesign.sizing.outcome.solution import SizingSolution
from isodesign.sizing.problem import SizingProblem

if TYPE_CHECKING:
    import pandas as pd

SOLVER = "CLARABEL (cvxpy)"
KEPT_INERTIAS = "the robot's own link masses (the convex method keeps every inertia)"
"""What the convex sizing assumes of the link masses (shown with them)."""


def min_cost(sizing: LinearSizing, problem: SizingProblem) -> SizingSolution:
    """The cheapest bounds meeting the requirements everywhere."""
    return sizing.min_cost(problem.levels)


def max_scale(sizing: LinearSizing, problem: SizingProblem) -> SizingSolution:
    """The largest requirement scale the budget buys."""
    budget, weights = problem.budget()
    return sizing.max_scale(problem.levels, budget, weights)


def size_convex(problem: SizingProblem) -> SizingResult:
    """Size ``problem`` with the convex method (see the module docstring)."""
    started = time.perf_counter()
    covered = problem.covered_robots()
    ops = [sizing_faces(robot, problem.q) for _, robot in covered]
    problem, keep = problem.excluding(np.min([op.jacobian_conditioning for op in ops], axis=0))
    ops = ops if np.all(keep) else [op.take(np.flatnonzero(keep)) for op in ops]
    parts = [
        with_wrench(requirement_coefficients(op, problem.weights), robot, problem.levels)
        for op, (_, robot) in zip(ops, covered, strict=True)
    ]
    coefficients = stacked_coefficients(parts)
    method: type[LinearSizing] = ConvexSizing
    if coefficients.coupling is not None:  # the faces couple joints: every row an LP row
        from isodesign.sizing.convex.facets import FacetSizing

        method = FacetSizing
    sizing = method.from_problem(problem.rows_of_every_robot(), coefficients)
    form: ConvexObjective = objective_form("convex", problem.spec.objective)
    solution = form(sizing, problem)
    tables: dict[str, pd.DataFrame] = {}
    if problem.spec.pareto is not None:
        tables["pareto"] = sizing.pareto(problem.levels, list(problem.spec.pareto.scales))
    manifest = problem.manifest("convex", SOLVER)
    manifest["budget"] = problem.budget()[0] if problem.spec.budget is not None else None
    manifest["link_masses"] = KEPT_INERTIAS
    return SizingResult.from_solution(
        problem,
        solution,
        manifest=manifest,
        started=started,
        tables=tables,
        reference_levels=problem.levels,
        known=(ops[0], parts[0]) if len(ops) == 1 else None,
    )
