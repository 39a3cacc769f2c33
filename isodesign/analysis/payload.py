"""The largest payload with which a requirement is still met at a configuration (docs/method.md,
*Loads at the operational point*).

The payload is a body of mass ``m`` whose centre is the operational point, with inertia
``m K`` about it (``K``, the gyration tensor [m^2] in the last link frame, zero for a point
mass): it replaces ``robot.payload``. Everything in the joint-space dynamics is affine in
``m``: ``A(m) = A_0 + m A_1`` (``A_1 = J_v^T J_v + J_w^T R K R^T J_w``), ``g(m)`` and the
Christoffel symbols likewise, while ``J`` and its Hessian do not depend on it. The terms are
therefore evaluated at ``m = 0`` and ``m = 1`` and interpolated, which is exact (up to
rounding) at every ``m``; the requirement rows are then computed from the interpolated terms
exactly as for any arm.

For a non-redundant arm ``R = A J^-1``, ``g`` and the velocity forms are affine in ``m``, so
every row's margin (slack minus norms of affine vectors minus the largest eigenvalue of an affine
matrix) is concave in ``m``: the masses that meet the requirement form an interval (it need not
contain 0: a payload can relieve a joint). With spare joints the faces depend on ``m`` through
``Lambda_t = (J_t A^-1 J_t^T)^-1``, which is not affine; without speed the feasible masses are
still an interval (for a point mass the payload acts as the extra wrench ``m (vdot - g)`` at
given task acceleration, which is affine in ``m`` jointly with the free internal acceleration),
with speed the interval is assumed. Either way the upper end is found by bisection on the exact
evaluation, to a relative width of :data:`MASS_TOLERANCE`, and the returned mass meets the
requirement.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from isodesign.analysis.faces import joint_value
from isodesign.analysis.requirement_rows import CapabilityRows, Requirement, rows_of_joint_space
from isodesign.arrays import FloatArray
from isodesign.description.robot import Payload, RobotDescription
from isodesign.dynamics.parameters import nominal_parameters
from isodesign.dynamics.terms import JointSpaceTerms
from isodesign.errors import ConfigError

MASS_TOLERANCE = 1e-12
"""Relative width [-] of the bracket the bisection stops at; the lower (feasible) end is returned."""

MASS_SCALE = 1.0
"""Mass [kg] at which the search for the upper end starts (doubling from there)."""

UNBOUNDED_MASS = 1e9
"""A requirement still met with this payload [kg] is met with any: the mass is reported as inf."""


@dataclass(frozen=True)
class PayloadLimit:
    """The payload masses with which a requirement is met at one configuration.

    Attributes:
        max_payload: The largest such mass [kg]; ``inf`` if unbounded, NaN if none (status).
        min_payload: The smallest such mass [kg] (0 when the empty arm meets the requirement).
        limit_joint: The actuators of the row that fails just above ``max_payload`` (0: none).
        status: ``"ok"``, ``"unbounded"``, ``"infeasible"`` (no mass meets it) or ``"singular"``.
    """

    max_payload: float
    min_payload: float
    limit_joint: int | str
    status: str


@dataclass(frozen=True, eq=False)
class PayloadTerms:
    """The joint-space terms at one configuration as an affine function of the payload mass.

    Attributes:
        empty: Terms without payload.
        per_kilogram: Terms with a payload of 1 kg minus ``empty``.
    """

    empty: JointSpaceTerms
    per_kilogram: JointSpaceTerms

    def at(self, mass: float) -> JointSpaceTerms:
        """The exact terms with a payload of ``mass`` [kg]."""
        return replace(
            self.empty,
            mass_matrix=self.empty.mass_matrix + mass * self.per_kilogram.mass_matrix,
            gravity=self.empty.gravity + mass * self.per_kilogram.gravity,
            christoffel=self.empty.christoffel + mass * self.per_kilogram.christoffel,
        )


def payload_terms(
    robot: RobotDescription, q: FloatArray, gyration: FloatArray | None = None
) -> PayloadTerms:
    """The terms of ``robot`` at configurations ``q`` (N, n) [rad], affine in the payload mass.

    Args:
        robot: The arm (its own payload is replaced).
        q: (N, n) configurations [rad].
        gyration: 3x3 payload inertia per kilogram about the operational point, last link
            frame axes [m^2] (default a point mass).
    """
    from isodesign.dynamics.compiled import compiled_model

    shape = np.zeros((3, 3)) if gyration is None else np.asarray(gyration, dtype=float)
    if shape.shape != (3, 3) or not np.all(np.isfinite(shape)):
        raise ConfigError("the payload gyration must be a finite 3x3 matrix", key="gyration")
    empty_robot = robot.with_payload(None)
    unit_robot = robot.with_payload(Payload(1.0, shape))
    empty = compiled_model(empty_robot).evaluate(q, nominal_parameters(empty_robot))
    unit = compiled_model(unit_robot).evaluate(q, nominal_parameters(unit_robot))
    per_kilogram = replace(
        unit,
        mass_matrix=unit.mass_matrix - empty.mass_matrix,
        gravity=unit.gravity - empty.gravity,
        christoffel=unit.christoffel - empty.christoffel,
    )
    return PayloadTerms(empty, per_kilogram)


def max_payload(
    robot: RobotDescription,
    q: FloatArray,
    requirement: Requirement,
    *,
    weights: FloatArray | None = None,
    gyration: FloatArray | None = None,
) -> PayloadLimit:
    """The largest payload at the operational point with which ``requirement`` is met at ``q``.

    Args:
        robot: The arm (torque bounds and task as described; its payload is replaced).
        q: (n,) configuration [rad].
        requirement: The levels to meet together.
        weights: Diagonal of the velocity weight ``W`` (default identity).
        gyration: 3x3 payload inertia per kilogram [m^2] (default a point mass).

    Raises:
        ConfigError: Bad q, or a requirement on a part the task lacks.
    """
    config = np.asarray(q, dtype=float).reshape(-1)
    if config.shape != (robot.dof,) or not np.all(np.isfinite(config)):
        raise ConfigError(f"q needs {robot.dof} finite joint values", key="q")
    requirement.check_task(robot.task)
    terms = payload_terms(robot, config[None, :], gyration)

    def rows(mass: float) -> CapabilityRows:
        return rows_of_joint_space(
            terms.at(mass), robot.task, robot.torque_lower, robot.torque_upper, weights
        )

    def margin(mass: float) -> float:
        return float(rows(mass).margin(requirement)[0])

    start = margin(0.0)
    if np.isnan(start):
        return PayloadLimit(np.nan, np.nan, 0, "singular")
    low = 0.0 if start >= 0.0 else _feasible_mass(margin)
    if low is None:
        return PayloadLimit(np.nan, np.nan, 0, "infeasible")
    lightest = 0.0 if start >= 0.0 else _boundary(margin, low, 0.0)[0]
    high = max(2.0 * low, MASS_SCALE)
    while margin(high) >= 0.0:
        low, high = high, 2.0 * high
        if high > UNBOUNDED_MASS:
            return PayloadLimit(np.inf, lightest, 0, "unbounded")
    heaviest, above = _boundary(margin, low, high)
    failing = rows(above)
    row = int(np.argmin(failing.margins(requirement)[0]))
    return PayloadLimit(heaviest, lightest, joint_value(failing.joints[row]), "ok")


def _boundary(
    margin: Callable[[float], float], feasible: float, infeasible: float
) -> tuple[float, float]:
    """Bisection between a feasible and an infeasible mass to :data:`MASS_TOLERANCE` of the
    larger: the final (feasible, infeasible) ends."""
    scale = max(abs(feasible), abs(infeasible))
    while abs(infeasible - feasible) > MASS_TOLERANCE * scale:
        middle = 0.5 * (feasible + infeasible)
        if margin(middle) >= 0.0:
            feasible = middle
        else:
            infeasible = middle
    return feasible, infeasible


def _feasible_mass(margin: Callable[[float], float]) -> float | None:
    """A mass that meets the requirement when the empty arm does not, or None.

    The margin is concave: walk a geometric grid of masses until it is met or starts to fall,
    then maximise it by golden section between the neighbours of the best grid point.
    """
    grid = MASS_SCALE * 2.0 ** np.arange(-30.0, 31.0)
    values = []
    for mass in grid:
        value = margin(float(mass))
        if value >= 0.0:
            return float(mass)
        if values and value < values[-1] and len(values) > 1:
            break
        values.append(value)
    best = int(np.argmax(values))
    left = 0.0 if best == 0 else float(grid[best - 1])
    right = float(grid[min(best + 1, len(grid) - 1)])
    ratio = (np.sqrt(5.0) - 1.0) / 2.0
    for _ in range(200):
        inner_left = right - ratio * (right - left)
        inner_right = left + ratio * (right - left)
        value_left, value_right = margin(inner_left), margin(inner_right)
        if max(value_left, value_right) >= 0.0:
            return inner_left if value_left >= 0.0 else inner_right
        if value_left < value_right:
            left = inner_left
        else:
            right = inner_right
        if right - left <= MASS_TOLERANCE * right:
            break
    return None
