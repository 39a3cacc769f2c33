"""Independent re-verification of a sized design by re-analysis.

The sized robot is evaluated afresh (its own rotor inertias, gear ratios and carried masses),
then checked two ways: the combined requirement ``(a, b, e)`` face by face from freshly
computed coefficients, and each requirement alone against the analysis layer's
:func:`isodesign.analysis.isotropy.isotropy` (``a_iso >= a``, ``b_iso >= b``, ``e_max >= e``).
With a force or moment asked, the analysis layer's requirement rows
(:mod:`isodesign.analysis.loads.requirement_rows`, normalised, from the joint-space terms) check
the combined requirement a third way.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from isodesign.analysis.faces import Faces
from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.sizing.coefficients import (
    RequirementCoefficients,
    RequirementLevels,
    requirement_coefficients,
    sizing_faces,
    with_wrench,
)

VERIFY_TOLERANCE = 1e-6
"""Relative tolerance of the re-verification (docs/method.md, *Re-verification*)."""


@dataclass(frozen=True, eq=False)
class Verification:
    """Re-analysis of a sized design at N configurations.

    Attributes:
        margin: (N, n) per joint, the smallest relative margin ``(offered - required) /
            offered`` of the faces that saturate it (face i is joint i when non-redundant) [-].
        a_iso: (N,) isotropic linear acceleration of the design [m/s^2] (analysis layer).
        b_iso: (N,) isotropic angular acceleration [rad/s^2].
        e_max: (N,) sustainable weighted speed [-].
        status: (N,) analysis status per configuration.
        levels: The requirement levels checked.
        tolerance: Relative tolerance [-].
        conditioning: (N,) ``sigma_min / sigma_max`` of J (``1 / kappa(J)``).
        required: (N, n) smallest symmetric bound meeting ``levels`` [N*m] (its larger face).
        rows_margin: (N,) with a wrench asked, the smallest margin of the analysis layer's
            requirement rows [-] (NaN where singular); None without.
    """

    margin: FloatArray
    a_iso: FloatArray
    b_iso: FloatArray
    e_max: FloatArray
    status: np.ndarray
    levels: RequirementLevels
    tolerance: float
    conditioning: FloatArray
    required: FloatArray
    rows_margin: FloatArray | None = None

    @property
    def worst_margin(self) -> float:
        return float(np.nanmin(self.margin)) if self.margin.size else np.inf

    @property
    def worst(self) -> tuple[int, int]:
        """(configuration, 1-based joint) of the smallest margin."""
        flat = int(np.nanargmin(self.margin))
        config, joint = np.unravel_index(flat, self.margin.shape)
        return int(config), int(joint) + 1

    @property
    def met(self) -> bool:
        """Every requirement holds everywhere, combined and alone, to ``tolerance``."""
        if np.any(np.isnan(self.margin)) or self.worst_margin < -self.tolerance:
            return False
        slack = 1.0 - self.tolerance
        if self.rows_margin is not None and not bool(np.all(self.rows_margin >= -self.tolerance)):
            return False
        return bool(
            _holds(self.a_iso, slack * self.levels.a)
            and _holds(self.b_iso, slack * self.levels.b)
            and _holds(self.e_max, np.sqrt(slack) * self.levels.e)
        )


def _holds(values: FloatArray, level: float) -> bool:
    """Every value reaches ``level``; a quantity the task lacks (NaN) only if none is asked."""
    return bool(np.all(values >= level) or (level == 0.0 and np.all(np.isnan(values))))


def verify_design(
    robot: RobotDescription,
    q: FloatArray,
    levels: RequirementLevels,
    *,
    weights: FloatArray | None = None,
    tolerance: float = VERIFY_TOLERANCE,
    known: tuple[Faces, RequirementCoefficients] | None = None,
) -> Verification:
    """Re-analyse ``robot`` (the sized design) at ``q`` against ``levels``.

    ``known``: the operational terms and requirement coefficients at ``q`` when the design
    keeps the inertias they were computed with (only its bounds differ), so neither the
    dynamics nor the velocity forms' eigenvalues are computed again.
    """
    from isodesign.analysis.isotropy import isotropy

    if known is None:
        op = sizing_faces(robot, q)
        coefficients = with_wrench(requirement_coefficients(op, weights), robot, levels)
    else:
        op, coefficients = known
    margin = coefficients.margins(robot.torque_lower, robot.torque_upper, levels)
    batch = isotropy(
        op,
        robot.torque_lower,
        robot.torque_upper,
        weights,
        form_extremes=(coefficients.velocity_upper, coefficients.velocity_lower),
    )
    return Verification(
        margin=margin,
        a_iso=np.asarray(batch.a_iso, dtype=float),
        b_iso=np.asarray(batch.b_iso, dtype=float),
        e_max=np.asarray(batch.e_max, dtype=float),
        status=np.asarray(batch.status),
        levels=levels,
        tolerance=tolerance,
        conditioning=np.asarray(op.jacobian_conditioning, dtype=float),
        required=coefficients.required_symmetric(levels),
        rows_margin=_rows_margin(robot, q, levels, weights) if levels.wrench else None,
    )


def _rows_margin(
    robot: RobotDescription, q: FloatArray, levels: RequirementLevels, weights: FloatArray | None
) -> FloatArray:
    """(N,) the smallest margin of the analysis layer's requirement rows at ``levels``."""
    from isodesign.analysis.loads.requirement_rows import Requirement, evaluate_capability_rows

    asked = Requirement(
        a_iso=levels.a, b_iso=levels.b, f_iso=levels.f, m_iso=levels.m, e_max=levels.e
    )
    return evaluate_capability_rows(robot, np.atleast_2d(q), weights).margin(asked)


def worst_of(verifications: list[Verification]) -> Verification:
    """One verification of a design used on several robots at the same configurations: per
    configuration and joint the smallest margin and the largest requirement, per configuration
    the smallest isotropic values and conditioning, the status of the robot with the smallest
    margin there."""
    if len(verifications) == 1:
        return verifications[0]
    first = verifications[0]

    def least(name: str) -> FloatArray:
        return np.min([getattr(v, name) for v in verifications], axis=0)

    worst_robot = np.argmin([np.min(v.margin, axis=1) for v in verifications], axis=0)
    status = np.array([v.status for v in verifications])[worst_robot, np.arange(worst_robot.size)]
    return Verification(
        margin=least("margin"),
        a_iso=least("a_iso"),
        b_iso=least("b_iso"),
        e_max=least("e_max"),
        status=status,
        levels=first.levels,
        tolerance=first.tolerance,
        conditioning=least("conditioning"),
        required=np.max([v.required for v in verifications], axis=0),
        rows_margin=None
        if any(v.rows_margin is None for v in verifications)
        else least("rows_margin"),
    )
