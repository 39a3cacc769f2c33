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
requirement. The search runs on all configurations of a batch at once (each with its own
bracket); for a non-redundant arm the faces themselves are interpolated, so an evaluation costs
norms and eigenvalues only.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from isodesign.analysis.columns import PAYLOAD_COLUMNS
from isodesign.analysis.faces import Faces, joint_label, joint_value
from isodesign.analysis.loads.requirement_rows import (
    CapabilityRows,
    Requirement,
    capability_rows,
    faces_of_joint_space,
)
from isodesign.analysis.loads.wrench import wrench_map
from isodesign.analysis.normalise import normalise, torque_bounds
from isodesign.arrays import FloatArray, IntArray
from isodesign.description.robot import Payload, RobotDescription
from isodesign.description.task import Task
from isodesign.dynamics.parameters import nominal_parameters
from isodesign.dynamics.terms import JointSpaceTerms
from isodesign.errors import ConfigError

MASS_TOLERANCE = 1e-12
"""Relative width [-] of the bracket the bisection stops at; the lower (feasible) end is returned."""

MASS_SCALE = 1.0
"""Mass [kg] at which the search for the upper end starts (doubling from there)."""

UNBOUNDED_MASS = 1e9
"""A requirement still met with this payload [kg] is met with any: the mass is reported as inf."""

SEARCH_GRID = MASS_SCALE * 2.0 ** np.arange(-10.0, 31.0)
"""Masses [kg] tried, in order, for a feasible one when the empty arm fails."""

MARGIN_ROUNDING = 1e-12
"""A margin that falls by less than this (relative) between grid masses has not fallen [-]."""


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
class PayloadBatch:
    """:class:`PayloadLimit` at N configurations.

    Attributes:
        max_payload: (N,) [kg].
        min_payload: (N,) [kg].
        limit_row: (N,) the failing row just above ``max_payload``, from 1 (0: none).
        status: (N,) as :attr:`PayloadLimit.status`.
        joints: Per row, its actuators (from 1).
    """

    max_payload: FloatArray
    min_payload: FloatArray
    limit_row: IntArray
    status: NDArray[np.str_]
    joints: tuple[tuple[int, ...], ...]

    def labels(self) -> list[str]:
        """Per configuration, the actuators of the limiting row (``""``: none)."""
        names = ("", *(joint_label(j) for j in self.joints))
        return [names[k] for k in self.limit_row.tolist()]

    def limit(self, index: int) -> PayloadLimit:
        """Configuration ``index`` as a :class:`PayloadLimit`."""
        row = int(self.limit_row[index])
        return PayloadLimit(
            float(self.max_payload[index]),
            float(self.min_payload[index]),
            0 if row == 0 else joint_value(self.joints[row - 1]),
            str(self.status[index]),
        )

    def to_columns(self, *, units: bool = True) -> dict[str, np.ndarray]:
        """``max_payload [kg]`` (or the field name) -> (N,) values."""
        return {
            (header if units else name): getattr(self, name)
            for name, header in PAYLOAD_COLUMNS.items()
        }


def _take_joint_space(js: JointSpaceTerms, index: np.ndarray) -> JointSpaceTerms:
    return JointSpaceTerms(*(getattr(js, name)[index] for name in js.__dataclass_fields__))


def _scaled(mass: FloatArray, values: FloatArray) -> FloatArray:
    return mass.reshape(mass.shape + (1,) * (values.ndim - 1)) * values


@dataclass(frozen=True, eq=False)
class PayloadTerms:
    """The terms at N configurations as affine functions of the payload mass.

    Attributes:
        empty: Joint-space terms without payload.
        per_kilogram: Joint-space terms with a payload of 1 kg minus ``empty``.
        task: The task.
        faces: For a non-redundant arm, the faces without payload and their change per
            kilogram (both affine, so interpolated); None with spare joints.
    """

    empty: JointSpaceTerms
    per_kilogram: JointSpaceTerms
    task: Task
    faces: tuple[Faces, Faces] | None

    def joint_space(self, mass: FloatArray) -> JointSpaceTerms:
        """The exact joint-space terms with payloads ``mass`` (N,) [kg]."""
        return replace(
            self.empty,
            mass_matrix=self.empty.mass_matrix + _scaled(mass, self.per_kilogram.mass_matrix),
            gravity=self.empty.gravity + _scaled(mass, self.per_kilogram.gravity),
            christoffel=self.empty.christoffel + _scaled(mass, self.per_kilogram.christoffel),
        )

    def take(self, index: np.ndarray) -> PayloadTerms:
        """The configurations selected by ``index``."""
        faces = None if self.faces is None else tuple(f.take(index) for f in self.faces)
        return PayloadTerms(
            _take_joint_space(self.empty, index),
            _take_joint_space(self.per_kilogram, index),
            self.task,
            faces,  # type: ignore[arg-type]
        )

    def rows(
        self,
        mass: FloatArray,
        lower: FloatArray,
        upper: FloatArray,
        weights: FloatArray | None = None,
    ) -> CapabilityRows:
        """The requirement rows with payloads ``mass`` (N,) [kg] under bounds ``lower``, ``upper``."""
        if self.faces is None:
            js = self.joint_space(mass)
            faces = faces_of_joint_space(js, self.task)
            wrench = wrench_map(js, self.task)
        else:
            base, change = self.faces
            faces = replace(
                base,
                **{
                    name: getattr(base, name) + _scaled(mass, getattr(change, name))
                    for name in ("linear", "angular", "gravity", "velocity_forms", "torque_map")
                },
            )
            wrench = wrench_map(self.empty, self.task)  # its gravity is not used when m = n
        return capability_rows(normalise(faces, lower, upper), faces, wrench, weights)


def payload_terms(
    robot: RobotDescription,
    q: FloatArray,
    gyration: FloatArray | None = None,
    task: Task | None = None,
) -> PayloadTerms:
    """The terms of ``robot`` at configurations ``q`` (N, n) [rad], affine in the payload mass.

    Args:
        robot: The arm (its own payload is replaced).
        q: (N, n) configurations [rad].
        gyration: 3x3 payload inertia per kilogram about the operational point, last link
            frame axes [m^2] (default a point mass).
        task: The task (default the robot's).

    Raises:
        ConfigError: A gyration that is not a finite 3x3 matrix.
    """
    from isodesign.dynamics.compiled import compiled_model

    task = robot.task if task is None else task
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
    faces = None
    if task.is_full and robot.dof == task.dimension:
        base, loaded = faces_of_joint_space(empty, task), faces_of_joint_space(unit, task)
        change = replace(
            base,
            **{
                name: getattr(loaded, name) - getattr(base, name)
                for name in ("linear", "angular", "gravity", "velocity_forms", "torque_map")
            },
        )
        faces = (base, change)
    return PayloadTerms(empty, per_kilogram, task, faces)


def max_payloads(
    robot: RobotDescription,
    q: FloatArray,
    requirement: Requirement,
    *,
    weights: FloatArray | None = None,
    gyration: FloatArray | None = None,
) -> PayloadBatch:
    """The largest payload with which ``requirement`` is met, at N configurations at once.

    Args:
        robot: The arm (torque bounds and task as described; its payload is replaced).
        q: (N, n) configurations [rad].
        requirement: The levels to meet together.
        weights: Diagonal of the velocity weight ``W`` (default identity).
        gyration: 3x3 payload inertia per kilogram [m^2] (default a point mass).

    Raises:
        ConfigError: Bad q, or a requirement on a part the task lacks.
    """
    bounds = [(robot.torque_lower, robot.torque_upper)]
    return max_payloads_of_variants(
        robot, q, requirement, bounds, weights=weights, gyration=gyration
    )[0]


def max_payloads_of_variants(
    robot: RobotDescription,
    q: FloatArray,
    requirement: Requirement,
    bounds: Sequence[tuple[FloatArray, FloatArray]],
    *,
    weights: FloatArray | None = None,
    gyration: FloatArray | None = None,
) -> list[PayloadBatch]:
    """:func:`max_payloads` under each pair of joint-side torque bounds ``(lower, upper)``
    [N*m], the terms evaluated once (a study's variants of one design)."""
    config = np.atleast_2d(np.asarray(q, dtype=float))
    if config.shape[1:] != (robot.dof,) or not np.all(np.isfinite(config)):
        raise ConfigError(f"q needs {robot.dof} finite joint values per configuration", key="q")
    requirement.check_task(robot.task)
    terms = payload_terms(robot, config, gyration)
    found = []
    for lower, upper in bounds:
        low, high = torque_bounds(lower, upper, *config.shape)
        found.append(_Search(terms, requirement, low, high, weights).run())
    return found


def max_payload(
    robot: RobotDescription,
    q: FloatArray,
    requirement: Requirement,
    *,
    weights: FloatArray | None = None,
    gyration: FloatArray | None = None,
) -> PayloadLimit:
    """:func:`max_payloads` at one configuration ``q`` (n,) [rad]."""
    config = np.asarray(q, dtype=float).reshape(-1)
    if config.shape != (robot.dof,):
        raise ConfigError(f"q needs {robot.dof} finite joint values", key="q")
    batch = max_payloads(robot, config[None], requirement, weights=weights, gyration=gyration)
    return batch.limit(0)


@dataclass(frozen=True, eq=False)
class _Search:
    """The batched search of :func:`max_payloads` (every step on the unsettled configurations)."""

    terms: PayloadTerms
    requirement: Requirement
    lower: FloatArray  # (N, n) [N*m]
    upper: FloatArray
    weights: FloatArray | None

    def rows(self, mass: FloatArray, index: np.ndarray) -> CapabilityRows:
        return self.terms.take(index).rows(mass, self.lower[index], self.upper[index], self.weights)

    def margin(self, mass: FloatArray, index: np.ndarray) -> FloatArray:
        return self.rows(mass, index).margin(self.requirement)

    def run(self) -> PayloadBatch:
        count = self.terms.empty.q.shape[0]
        every = np.arange(count)
        start = self.margin(np.zeros(count), every)
        heaviest, lightest = np.full(count, np.nan), np.full(count, np.nan)
        status = np.full(count, "ok", dtype="<U16")
        status[np.isnan(start)] = "singular"
        low = np.where(start >= 0.0, 0.0, np.nan)
        failing = np.flatnonzero(start < 0.0)
        if failing.size:
            found = self.feasible_masses(failing)
            low[failing] = found
            status[failing[np.isnan(found)]] = "infeasible"
            known = failing[~np.isnan(found)]
            if known.size:
                lightest[known] = self.bisect(known, low[known], np.zeros(known.size))[0]
        lightest[start >= 0.0] = 0.0
        active = np.flatnonzero(status == "ok")
        high = np.maximum(2.0 * np.nan_to_num(low), MASS_SCALE)
        above = np.full(count, np.nan)
        while active.size:
            met = self.margin(high[active], active) >= 0.0
            settled = active[~met]
            above[settled] = high[settled]
            growing = active[met]
            low[growing], high[growing] = high[growing], 2.0 * high[growing]
            unbounded = growing[high[growing] > UNBOUNDED_MASS]
            status[unbounded], heaviest[unbounded] = "unbounded", np.inf
            active = growing[high[growing] <= UNBOUNDED_MASS]
        bounded = np.flatnonzero(status == "ok")
        limit_row = np.zeros(count, dtype=np.int64)
        if bounded.size:
            heaviest[bounded], above[bounded] = self.bisect(bounded, low[bounded], above[bounded])
            margins = self.rows(above[bounded], bounded).margins(self.requirement)
            limit_row[bounded] = np.argmin(margins, axis=1) + 1
        joints = self.rows(np.zeros(1), every[:1]).joints
        return PayloadBatch(heaviest, lightest, limit_row, status, joints)

    def bisect(
        self, index: np.ndarray, feasible: FloatArray, infeasible: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """Bisection of every bracket to :data:`MASS_TOLERANCE` of its larger end: the final
        (feasible, infeasible) ends."""
        feasible, infeasible = feasible.copy(), infeasible.copy()
        while True:
            scale = np.maximum(np.abs(feasible), np.abs(infeasible))
            open_ = np.abs(infeasible - feasible) > MASS_TOLERANCE * scale
            if not open_.any():
                return feasible, infeasible
            middle = 0.5 * (feasible[open_] + infeasible[open_])
            met = self.margin(middle, index[open_]) >= 0.0
            chosen = np.flatnonzero(open_)
            feasible[chosen[met]] = middle[met]
            infeasible[chosen[~met]] = middle[~met]

    def feasible_masses(self, index: np.ndarray) -> FloatArray:
        """Per configuration of ``index`` (whose empty arm fails), a mass that meets the
        requirement, or NaN: the margin is concave, so walk :data:`SEARCH_GRID` until it is met
        or falls, then maximise it by golden section around the best grid point."""
        found = np.full(index.size, np.nan)
        margins = np.full((index.size, SEARCH_GRID.size), -np.inf)
        walking = np.ones(index.size, dtype=bool)
        for k, mass in enumerate(SEARCH_GRID):
            if not walking.any():
                break
            value = self.margin(np.full(walking.sum(), mass), index[walking])
            margins[walking, k] = value
            rows = np.flatnonzero(walking)
            met = value >= 0.0
            found[rows[met]] = mass
            if k >= 2:  # past the maximum of a concave margin nothing is met
                previous = margins[rows, k - 1]
                fallen = value < previous - MARGIN_ROUNDING * (1.0 + np.abs(previous))
                walking[rows[fallen]] = False
            walking[rows[met]] = False
        pending = np.flatnonzero(np.isnan(found))
        if pending.size:
            best = np.argmax(margins[pending], axis=1)
            left = np.where(best == 0, 0.0, SEARCH_GRID[np.maximum(best - 1, 0)])
            right = SEARCH_GRID[np.minimum(best + 1, SEARCH_GRID.size - 1)]
            found[pending] = self.golden_section(index[pending], left, right)
        return found

    def golden_section(self, index: np.ndarray, left: FloatArray, right: FloatArray) -> FloatArray:
        """Per configuration, a mass in ``[left, right]`` that meets the requirement, or NaN."""
        ratio = (np.sqrt(5.0) - 1.0) / 2.0
        found = np.full(index.size, np.nan)
        active = np.ones(index.size, dtype=bool)
        left, right = left.copy(), right.copy()
        while active.any():
            rows = np.flatnonzero(active)
            inner_left = right[rows] - ratio * (right[rows] - left[rows])
            inner_right = left[rows] + ratio * (right[rows] - left[rows])
            value_left = self.margin(inner_left, index[rows])
            value_right = self.margin(inner_right, index[rows])
            met_left, met_right = value_left >= 0.0, value_right >= 0.0
            found[rows[met_right]] = inner_right[met_right]
            found[rows[met_left]] = inner_left[met_left]
            rising = value_left < value_right
            left[rows[rising]] = inner_left[rising]
            right[rows[~rising]] = inner_right[~rising]
            narrow = right[rows] - left[rows] <= MASS_TOLERANCE * np.maximum(
                right[rows], MASS_SCALE
            )
            active[rows[met_left | met_right | narrow]] = False
        return found
