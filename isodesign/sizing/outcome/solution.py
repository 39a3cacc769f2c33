"""The outcome of one solve of a sizing method, before re-verification."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.sizing.coefficients import RequirementLevels

FOUND = ("optimal", "optimal_inaccurate")
"""Statuses that carry a design."""


@dataclass(frozen=True, eq=False, kw_only=True)
class SizingSolution:
    """The outcome of one solve of any sizing method (the convex LPs, the NLP, the catalogue
    search), in the same terms; :attr:`found` says whether it carries a design.

    Attributes:
        status: ``optimal``, ``optimal_inaccurate``, ``infeasible`` (proven) or
            ``solver_error`` (the solver failed; nothing is known about feasibility).
        torque_bound: (n,) symmetric joint-side bounds [N*m]; NaN unless a solution is present.
        levels: The requirement levels the bounds meet (scaled for ``max_scale``).
        scale: The requirement scale ``t`` of ``max_scale`` (None otherwise).
        objective: Cost of the bounds, ``t``, or motor mass [kg]; NaN without a solution.
        iterations: Solver iterations.
        solve_time: Solver time [s].
        wall_time: Time including the solver interface [s].
        message: Human-readable outcome (the responsible joint and configuration if infeasible).
        limiting_joint: 1-based joint responsible for infeasibility, if known.
        limiting_config: 0-based configuration responsible for infeasibility, if known.
        details: Plain data for run.json (solver statuses, what was tried, rows used).
    """

    status: str
    torque_bound: FloatArray
    levels: RequirementLevels
    scale: float | None = None
    objective: float = float("nan")
    iterations: int = 0
    solve_time: float = 0.0
    wall_time: float = 0.0
    message: str = ""
    limiting_joint: int | None = None
    limiting_config: int | None = None
    details: dict[str, object] = field(default_factory=dict)

    @property
    def found(self) -> bool:
        """Whether the status carries a design (:data:`FOUND`)."""
        return self.status in FOUND

    @classmethod
    def failure(
        cls,
        status: str,
        n: int,
        levels: RequirementLevels,
        message: str,
        *,
        joint: int | None = None,
        config: int | None = None,
        details: dict[str, object] | None = None,
    ) -> SizingSolution:
        """No design: ``status`` ``infeasible`` or ``solver_error`` for an ``n``-joint arm."""
        return cls(
            status=status,
            torque_bound=np.full(n, np.nan),
            levels=levels,
            message=message,
            limiting_joint=joint,
            limiting_config=config,
            details={} if details is None else details,
        )


ConvexSolution = SizingSolution
"""The former name of :class:`SizingSolution` (it was never the convex method's alone)."""
