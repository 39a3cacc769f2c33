"""An independent check of a by convex optimisation (cvxpy + Clarabel).

The ball ``|vdot| <= a`` centred at zero lies in the w-dot = 0 slice of the acceleration
polytope ``P = {vdot : -1 <= E_v vdot + g_tilde <= 1}``, so ``a`` is the distance from the
origin to the nearest face of P. Here the solver computes that distance itself, one small SOCP
per face ``f`` (normal ``c_f``, offset ``s_f``):

.. math::

    d_f = \\min_x \\ |x|_2 \\quad \\text{s.t.} \\quad c_f^T x \\ge s_f,

the nearest point outside the face's half-space; ``a = min_f d_f``. No row norm of the closed
form is used. The problem is built once with parameters (DPP) and re-solved for every face.

Each face is posed scaled (docs/method.md, *Other characteristics*): with ``m = max|c_f|``
and ``x = (s_f / m) y``, ``d_f = (s_f / m) min |y| s.t. (c_f / m)^T y >= 1``, whose data are all
of order one whatever the face's magnitude (rows of E_v span many decades on some arms, and a
face of round-off size sits at an enormous distance). The Chebyshev ball (the largest ball
centred anywhere, a different quantity) is also given, its rows scaled the same way.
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

FAR_FACE = 1e6
"""Faces farther than this many times a from the origin are posed only if the ball reaches them."""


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
    rows: np.ndarray, upper: np.ndarray, lower: np.ndarray, unit: float, statuses: list[str]
) -> float:
    """The Chebyshev radius, in a length ``unit`` of the order of the distances to the faces.

    Faces farther than :data:`FAR_FACE` units are left out first (their huge offsets are what
    makes the solver fail); the ball found is then checked against them, and only if it
    crosses one is the whole problem solved.
    """
    size = np.max(np.abs(rows), axis=1, keepdims=True)
    scaled = rows / size
    reach = np.linalg.norm(scaled, axis=1)
    limit_up, limit_low = upper / (size[:, 0] * unit), lower / (size[:, 0] * unit)
    near = np.minimum(limit_up, limit_low) / reach <= FAR_FACE

    import cvxpy as cp

    def solve(faces: np.ndarray) -> tuple[np.ndarray, float]:
        centre, radius = cp.Variable(rows.shape[1]), cp.Variable()
        constraints = [
            radius >= 0,
            scaled[faces] @ centre + radius * reach[faces] <= limit_up[faces],
            -scaled[faces] @ centre + radius * reach[faces] <= limit_low[faces],
        ]
        value = _solve(cp.Problem(cp.Maximize(radius), constraints), statuses)
        return np.asarray(centre.value), value

    if np.all(near):
        return unit * solve(near)[1]
    try:
        centre, radius = solve(near)
    except SolverError:  # the near faces alone may leave the slice unbounded
        radius = np.inf
    far = ~near
    inside = np.isfinite(radius) and np.all(
        np.abs(scaled[far] @ centre) + radius * reach[far] <= np.minimum(limit_up, limit_low)[far]
    )
    return unit * (radius if inside else solve(np.ones_like(near))[1])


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
    acting = np.max(np.abs(rows), axis=1) > negligible
    best = (np.inf, 0, "")
    statuses: list[str] = []
    for joint, row in enumerate(rows, start=1):
        if not acting[joint - 1]:
            continue
        size = np.max(np.abs(row))
        for face, sign, slack in (
            ("upper", 1.0, upper[joint - 1]),
            ("lower", -1.0, lower[joint - 1]),
        ):
            normal.value, offset.value = sign * row / size, 1.0
            distance = float(slack) / size * _solve(problem, statuses)
            if distance < best[0]:
                best = (distance, joint, face)
    unit = best[0] if np.isfinite(best[0]) and best[0] > 0.0 else 1.0
    return PolytopeCheck(
        a_iso=best[0],
        limit_joint=best[1],
        face=best[2],
        chebyshev_radius=_chebyshev_radius(
            rows[acting], upper[acting], lower[acting], unit, statuses
        ),
        status=next((s for s in statuses if s != OPTIMAL), OPTIMAL),
    )
