"""Clarabel through cvxpy for the sizing LPs: its settings, a timed solve, and the solution of
a solved problem (the convex and the facet sizing both read them from here)."""

from __future__ import annotations

import time
import warnings

import cvxpy as cp

from isodesign.arrays import FloatArray
from isodesign.sizing.coefficients import RequirementLevels
from isodesign.sizing.outcome.solution import SizingSolution

SOLVER_SETTINGS = {"tol_gap_abs": 1e-10, "tol_gap_rel": 1e-10, "tol_feas": 1e-10}
"""Clarabel tolerances (tighter than its defaults: the tests compare bounds to 1e-6 relative)."""
SOLVED = (cp.OPTIMAL, cp.OPTIMAL_INACCURATE)


def timed_solve(problem: cp.Problem) -> tuple[float, str | None]:
    """Solve with Clarabel: the wall time [s] and, if Clarabel raised, why."""
    start = time.perf_counter()
    try:
        problem.solve(solver=cp.CLARABEL, **SOLVER_SETTINGS)
    except cp.SolverError as error:
        return time.perf_counter() - start, f"Clarabel failed: {error}"
    return time.perf_counter() - start, None


def solved_status(problem: cp.Problem) -> str:
    """``optimal``, or ``optimal_inaccurate`` with a warning."""
    if problem.status == cp.OPTIMAL_INACCURATE:
        warnings.warn("Clarabel returned an inaccurate solution", RuntimeWarning, stacklevel=3)
        return "optimal_inaccurate"
    return "optimal"


def solved_solution(
    problem: cp.Problem,
    bound: FloatArray,
    levels: RequirementLevels,
    wall: float,
    status: str | None = None,
    **fields,
) -> SizingSolution:
    """The solution of a solved ``problem``: its status (``status`` if already read), Clarabel's
    iterations and solve time."""
    stats = problem.solver_stats
    return SizingSolution(
        status=status or solved_status(problem),
        torque_bound=bound,
        levels=levels,
        iterations=int(stats.num_iters or 0),
        solve_time=float(stats.solve_time or 0.0),
        wall_time=wall,
        **fields,
    )
