"""The rows of the sizing LP that can bind: per joint, the upper envelope of its requirements.

Along a requirement direction ``(a, b, e^2)``, scaled by ``t >= 0``, the row of configuration
``k``, joint ``j`` and face ``f`` asks ``tau_j >= c + t d`` with intercept ``c = +-g_kj`` and
slope ``d >= 0`` (acceleration and velocity torque). A row whose ``(c, d)`` is below another
row's in both is below it for every ``t >= 0`` and can never bind, so only the Pareto-maximal
rows of each joint are candidates: typically a few dozen of 2N. The LP solved on them is checked
against every row and any violated row is added back (:func:`violated_rows`), which keeps the
answer that of the full LP whatever the direction it is later solved in.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.sizing.coefficients import RequirementCoefficients, RequirementLevels

UPPER, LOWER = 0, 1
"""Faces: ``tau >= g + ...`` (upper bound) and ``tau >= -g + ...`` (lower bound)."""


@dataclass(frozen=True, eq=False)
class RowSet:
    """LP rows by (configuration, joint, face); configurations index the coefficients given.

    Attributes:
        config: (R,) 0-based configuration of each row.
        joint: (R,) 0-based joint.
        face: (R,) :data:`UPPER` or :data:`LOWER`.
    """

    config: np.ndarray
    joint: np.ndarray
    face: np.ndarray

    def __len__(self) -> int:
        return int(self.config.size)

    def key(self) -> bytes:
        return np.stack([self.config, self.joint, self.face]).tobytes()

    def union(self, other: RowSet) -> RowSet:
        stacked = np.unique(
            np.concatenate(
                [
                    np.stack([self.config, self.joint, self.face]),
                    np.stack([other.config, other.joint, other.face]),
                ],
                axis=1,
            ),
            axis=1,
        )
        return RowSet(stacked[0], stacked[1], stacked[2])

    @classmethod
    def empty(cls) -> RowSet:
        none = np.zeros(0, dtype=np.int64)
        return cls(none, none.copy(), none.copy())


def lines(
    coefficients: RequirementCoefficients, levels: RequirementLevels
) -> tuple[FloatArray, FloatArray]:
    """(2, N, n) intercepts ``+-g`` [N*m] and slopes [N*m per unit scale] of every row."""
    intercept = np.stack([coefficients.gravity, -coefficients.gravity])
    slope = np.stack([coefficients.dynamic_upper(levels), coefficients.dynamic_lower(levels)])
    return intercept, slope


def envelope_rows(coefficients: RequirementCoefficients, levels: RequirementLevels) -> RowSet:
    """Per joint, the rows on the Pareto front of (intercept, slope) over both faces."""
    intercept, slope = lines(coefficients, levels)
    count, n = coefficients.count, coefficients.dof
    chosen = []
    for j in range(n):
        c = intercept[:, :, j].reshape(-1)
        d = slope[:, :, j].reshape(-1)
        order = np.lexsort((-c, -d))  # slope descending, then intercept descending
        best_before = np.maximum.accumulate(c[order])
        keep = np.ones(order.size, dtype=bool)
        keep[1:] = c[order][1:] > best_before[:-1]
        flat = order[keep]
        chosen.append((flat % count, np.full(flat.size, j), flat // count))
    if not chosen or count == 0:
        return RowSet.empty()
    config, joint, face = (
        np.concatenate(parts).astype(np.int64) for parts in zip(*chosen, strict=True)
    )
    return RowSet(config, joint, face)


def largest_requirement(
    coefficients: RequirementCoefficients, levels: RequirementLevels, scale: float = 1.0
) -> tuple[FloatArray, np.ndarray, np.ndarray]:
    """Per joint, the largest ``c + scale d`` over every row [N*m], its configuration and face."""
    intercept, slope = lines(coefficients, levels)
    value = intercept + scale * slope  # (2, N, n)
    n = coefficients.dof
    if coefficients.count == 0:
        zeros = np.zeros(n, dtype=np.int64)
        return np.zeros(n), zeros, zeros
    flat = value.transpose(2, 0, 1).reshape(n, -1)
    best = np.argmax(flat, axis=1)
    count = coefficients.count
    return flat[np.arange(n), best], best % count, best // count


def violated_rows(
    coefficients: RequirementCoefficients,
    levels: RequirementLevels,
    bound: FloatArray,
    scale: float,
    tolerance: float,
) -> RowSet:
    """Per joint, the most violated row at ``bound`` [N*m] and requirement ``scale`` (if its
    excess is above ``tolerance`` relative to the bound)."""
    need, config, face = largest_requirement(coefficients, levels, scale)
    violated = need > bound * (1 + tolerance) + tolerance * np.max(np.abs(bound), initial=0.0)
    joints = np.flatnonzero(violated)
    return RowSet(config[joints], joints.astype(np.int64), face[joints])


def row_terms(coefficients: RequirementCoefficients, rows: RowSet) -> dict[str, np.ndarray]:
    """Per row: its joint and the constant coefficients of its requirement (gravity with the
    face's sign, linear, angular, force, moment, the face's velocity extreme)."""
    upper = rows.face == UPPER
    index = (rows.config, rows.joint)
    statics = {
        name: np.zeros(len(rows)) if values is None else values[index]
        for name, values in (("force", coefficients.force), ("moment", coefficients.moment))
    }
    return {
        **statics,
        "joint": rows.joint,
        "gravity": np.where(upper, 1.0, -1.0) * coefficients.gravity[index],
        "linear": coefficients.linear[index],
        "angular": coefficients.angular[index],
        "velocity": np.where(
            upper, coefficients.velocity_upper[index], coefficients.velocity_lower[index]
        ),
    }


def row_units(
    terms: dict[str, np.ndarray], levels: RequirementLevels, floors: FloatArray
) -> FloatArray:
    """Per joint, its largest row requirement [N*m] (at least ``floors``): rows divided by it
    have O(1) coefficients however many decades the requirements span."""
    size = (
        np.abs(terms["gravity"])
        + levels.a * terms["linear"]
        + levels.b * terms["angular"]
        + levels.f * terms["force"]
        + levels.m * terms["moment"]
        + levels.e2 * terms["velocity"]
    )
    unit = np.maximum(np.zeros(floors.size), floors)
    np.maximum.at(unit, terms["joint"], size)
    top = float(np.max(unit, initial=0.0))
    return np.maximum(unit, 1e-9 * top) if top > 0 else np.ones(floors.size)
