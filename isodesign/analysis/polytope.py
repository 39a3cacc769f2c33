"""An independent check of a by convex optimisation (cvxpy + Clarabel).

The ball ``|vdot| <= a`` centred at zero lies in the w-dot = 0 slice of the acceleration
polytope ``P = {vdot : -1 <= E_v vdot + g_tilde <= 1}``, so ``a`` is the distance from the
origin to the nearest face of P. Here the solver computes that distance itself, one small SOCP
per face ``f`` (normal ``c_f``, offset ``s_f``):

.. math::

    d_f = \\min_x \\ |x|_2 \\quad \\text{s.t.} \\quad c_f^T x \\ge s_f,

the nearest point outside the face's half-space; ``a = min_f d_f``. No row norm of the closed
form is used. The problem is built once with parameters (DPP) and re-solved for every face.
The Chebyshev ball (the largest ball centred anywhere, a different quantity) is also given.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import TYPE_CHECKING

import numpy as np

from isodesign.analysis.normalise import NormalisedTerms
from isodesign.errors import ConfigError, SolverError

if TYPE_CHECKING:  # cvxpy is imported at the first solve: importing it costs ~1 s
    import cvxpy as cp

OPTIMAL = "optimal"
"""cvxpy's status of a solved problem (``cvxpy.OPTIMAL``)."""
SOLVER_SETTINGS = {"tol_gap_abs": 1e-12, "tol_gap_rel": 1e-12, "tol_feas": 1e-12}
"""Clarabel tolerances: tight, so the check resolves 1e-6 agreement with margin."""

FACE_NORMAL_TOLERANCE = 1e-12
"""Faces whose normal is below this times the largest entry of E_v are treated as absent."""


@dataclass(frozen=True)
class PolytopeCheck:
    """The optimisation-based isotropic linear acceleration of one configuration.

    Attributes:
        a_iso: Distance from the origin to the nearest face of the w-dot = 0 slice [m/s^2].
        limit_joint: Actuator of the nearest face, from 1.
        face: ``"upper"`` or ``"lower"``.
        chebyshev_radius: Radius of the largest ball anywhere in the slice [m/s^2].
        status: ``optimal``, or the first other solver status met (e.g. ``optimal_inaccurate``).
    """

    a_iso: float
    limit_joint: int
    face: str
    chebyshev_radius: float
    status: str


@cache
def _distance_problem(dimension: int) -> tuple[cp.Problem, cp.Parameter, cp.Parameter]:
    import cvxpy as cp

    point = cp.Variable(dimension)
    normal = cp.Parameter(dimension)
    offset = cp.Parameter()
    problem = cp.Problem(cp.Minimize(cp.norm(point, 2)), [normal @ point >= offset])
    return problem, normal, offset


def _solve(problem: cp.Problem, statuses: list[str]) -> float:
    import cvxpy as cp

    try:
        problem.solve(solver=cp.CLARABEL, **SOLVER_SETTINGS)
    except cp.error.SolverError as error:  # e.g. data too badly scaled for the solver
        raise SolverError(f"Clarabel failed on the polytope check: {error}", problem) from None
    if problem.status not in cp.settings.SOLUTION_PRESENT:
        raise SolverError(f"Clarabel returned {problem.status} for the polytope check", problem)
    statuses.append(str(problem.status))
    return float(problem.value)


def _chebyshev_radius(
    rows: np.ndarray, upper: np.ndarray, lower: np.ndarray, statuses: list[str]
) -> float:
    import cvxpy as cp

    centre, radius = cp.Variable(rows.shape[1]), cp.Variable()
    constraints = [radius >= 0]
    for row, s_up, s_low in zip(rows, upper, lower, strict=True):
        reach = radius * np.linalg.norm(row)  # support function of the ball along the face normal
        constraints += [row @ centre + reach <= s_up, -row @ centre + reach <= s_low]
    return _solve(cp.Problem(cp.Maximize(radius), constraints), statuses)


def isotropic_acceleration_by_optimisation(norm: NormalisedTerms, index: int) -> float:
    """a [m/s^2] of configuration ``index`` computed by Clarabel; see :func:`polytope_check`."""
    return polytope_check(norm, index).a_iso


def polytope_check(norm: NormalisedTerms, index: int) -> PolytopeCheck:
    """a of configuration ``index`` computed by Clarabel (see the module docstring).

    Raises:
        ConfigError: The configuration is singular or gravity alone exceeds a bound (the
            origin is outside the polytope, so no ball centred there fits).
        SolverError: Clarabel did not return a solution.
    """
    if norm.singular[index]:
        raise ConfigError(f"configuration {index} is singular: no polytope check", key="q")
    rows = norm.linear[index]
    upper, lower = norm.slack_upper[index], norm.slack_lower[index]
    if np.any(np.minimum(upper, lower) < 0.0):
        raise ConfigError(f"configuration {index}: gravity alone exceeds a torque bound", key="q")
    problem, normal, offset = _distance_problem(rows.shape[1])
    # NOTE: a face whose normal is round-off (an actuator that cannot act on vdot here) lies at
    # infinity; posing it would make Clarabel report the problem infeasible.
    negligible = FACE_NORMAL_TOLERANCE * np.max(np.abs(rows))
    best = (np.inf, 0, "")
    statuses: list[str] = []
    for joint, row in enumerate(rows, start=1):
        for face, sign, slack in (
            ("upper", 1.0, upper[joint - 1]),
            ("lower", -1.0, lower[joint - 1]),
        ):
            if np.max(np.abs(row)) <= negligible:
                continue
            normal.value, offset.value = sign * row, float(slack)
            distance = _solve(problem, statuses)
            if distance < best[0]:
                best = (distance, joint, face)
    return PolytopeCheck(
        a_iso=best[0],
        limit_joint=best[1],
        face=best[2],
        chebyshev_radius=_chebyshev_radius(rows, upper, lower, statuses),
        status=next((s for s in statuses if s != OPTIMAL), OPTIMAL),
    )
