"""The contract of a convex sizing, and what its LPs share.

A convex sizing holds the required-torque coefficients of a set of configurations (fixed
inertias, so every requirement is linear in the symmetric torque bounds ``tau`` and in
``(a, b, e^2)``) and the limits of the bounds, and answers three questions:
:meth:`LinearSizing.min_cost`, :meth:`LinearSizing.max_scale` and, for an infeasible verdict,
:meth:`LinearSizing.diagnose`. :class:`~isodesign.sizing.convex.per_joint.ConvexSizing` (each
row involves one joint) and :class:`~isodesign.sizing.convex.facets.FacetSizing` (faces couple
joints) implement it; the objective forms of :mod:`isodesign.sizing.convex.method` and the
Pareto sweep use only this contract. Only a per-joint sizing also has a closed form
(:class:`ClosedForm`).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.errors import ConfigError
from isodesign.sizing.coefficients import RequirementCoefficients, RequirementLevels
from isodesign.sizing.convex.closed_form import JointLimits
from isodesign.sizing.outcome.solution import SizingSolution
from isodesign.sizing.problem import SizingProblem, joint_values

if TYPE_CHECKING:  # cvxpy is imported by the first LP built, pandas by a Pareto table
    import cvxpy as cp
    import pandas as pd

Diagnosis = tuple[int | None, int | None, str]
"""The 1-based joint and the configuration responsible for infeasibility (None if unknown),
and a message naming them."""


@runtime_checkable
class ClosedForm(Protocol):
    """A sizing whose least feasible bounds are known without a solver."""

    def closed_form(self, levels: RequirementLevels) -> FloatArray:
        """Per joint, the least bounds [N*m] meeting ``levels`` everywhere (caps aside)."""
        ...


class LinearSizing(ABC):
    """The sizing LPs over a fixed set of configurations, built once and re-solved.

    Args:
        coefficients: Required-torque coefficients (fixed inertias) at N configurations.
        gear_ratios: (n,) gear ratios [-] (shared motors have equal ``tau_i / |G_i|``).
        cost: (n,) cost per N*m of joint-side bound; ones if None.
        caps: (n,) largest allowed bound [N*m] per joint (NaN or None entries: no cap).
        lower_bounds: (n,) smallest allowed bound [N*m] per joint (NaN/None: none).
        shared_motors: Groups of 0-based joints that use one motor type.
        baseline: (n,) present bounds [N*m] from which ``max_scale`` adds torque.
        config_ids: (N,) the names of the configurations in messages (default 0..N-1).
    """

    def __init__(
        self,
        coefficients: RequirementCoefficients,
        *,
        gear_ratios: FloatArray,
        cost: FloatArray | None = None,
        caps: FloatArray | None = None,
        lower_bounds: FloatArray | None = None,
        shared_motors: tuple[tuple[int, ...], ...] = (),
        baseline: FloatArray | None = None,
        config_ids: np.ndarray | None = None,
    ):
        n = coefficients.dof
        self.coefficients = coefficients
        regular = ~coefficients.singular
        self.regular = coefficients.take(regular)
        ids = np.arange(coefficients.count) if config_ids is None else np.asarray(config_ids)
        self.config_ids = ids
        self.regular_ids = ids[regular]
        self.n = n
        self.cost = np.ones(n) if cost is None else np.asarray(cost, dtype=float)
        self.limits = JointLimits(
            gear_ratios=np.abs(np.asarray(gear_ratios, dtype=float)),
            caps=joint_values(caps, n, np.inf),
            lower_bounds=joint_values(lower_bounds, n, 0.0),
            shared_motors=tuple(tuple(g) for g in shared_motors),
        )
        self.caps, self.lower_bounds = self.limits.caps, self.limits.lower_bounds
        self.shared_motors = self.limits.shared_motors
        self.baseline = None if baseline is None else np.asarray(baseline, dtype=float)
        self._min_cost: tuple[cp.Problem, cp.Expression, tuple[cp.Parameter, ...]] | None = None

    @classmethod
    def from_problem(cls, problem: SizingProblem, coefficients: RequirementCoefficients):
        """The LPs of ``problem`` (on top of its robot's own bounds) at ``coefficients``."""
        return cls(
            coefficients,
            gear_ratios=problem.robot.gear_ratios,
            cost=problem.cost,
            caps=problem.caps,
            lower_bounds=problem.lower_bounds,
            shared_motors=problem.shared_motors,
            baseline=problem.baseline,
            config_ids=problem.config_ids,
        )

    # ----- the contract ----------------------------------------------------------------------
    @abstractmethod
    def min_cost(self, levels: RequirementLevels) -> SizingSolution:
        """The cheapest bounds meeting ``levels`` at every configuration."""

    @abstractmethod
    def max_scale(
        self, levels: RequirementLevels, budget: float, budget_cost: FloatArray | None = None
    ) -> SizingSolution:
        """The largest ``t`` such that ``levels.scaled(t)`` is met everywhere, adding at most
        ``budget`` of ``budget_cost @ (tau - baseline)`` (ones: added joint-side torque [N*m])."""

    @abstractmethod
    def diagnose(self, levels: RequirementLevels) -> Diagnosis:
        """Who is responsible when no bounds within the caps meet ``levels``."""

    def pareto(self, levels: RequirementLevels, scales: list[float]) -> pd.DataFrame:
        """Requirement scale against cost: ``min_cost`` re-solved (DPP) at ``levels.scaled(s)``."""
        import pandas as pd

        rows = []
        for s in scales:
            solution = self.min_cost(levels.scaled(float(s)))
            row = {
                "scale [-]": float(s),
                "a_iso [m/s^2]": solution.levels.a,
                "b_iso [rad/s^2]": solution.levels.b,
                "e_max [-]": solution.levels.e,
                **(
                    {"f_iso [N]": solution.levels.f, "m_iso [N*m]": solution.levels.m}
                    if levels.wrench
                    else {}
                ),
                "cost": solution.objective,
                "status": solution.status,
            }
            for i in range(self.n):
                row[f"torque_bound_{i + 1} [N*m]"] = solution.torque_bound[i]
            rows.append(row)
        return pd.DataFrame(rows)

    # ----- what both LPs share -------------------------------------------------------------
    def _budget_weights(
        self, levels: RequirementLevels, budget_cost: FloatArray | None
    ) -> tuple[FloatArray, SizingSolution | None]:
        """``max_scale``'s checks: the budget's weights, and the answer if a configuration is
        singular (else None)."""
        if self.baseline is None:
            raise ConfigError("max_scale needs the baseline bounds (the robot's own)")
        weights = np.ones(self.n) if budget_cost is None else np.asarray(budget_cost, dtype=float)
        return weights, self._singular_problem(levels)

    def _singular_problem(self, levels: RequirementLevels) -> SizingSolution | None:
        if not np.any(self.coefficients.singular):
            return None
        config = int(self.config_ids[np.flatnonzero(self.coefficients.singular)[0]])
        return SizingSolution.failure(
            "infeasible",
            self.n,
            levels,
            f"configuration {config} is kinematically singular: no finite torque gives an "
            "isotropic acceleration or speed there (remove it from the study, or leave out "
            "near-singular configurations with sizing.exclude)",
            config=config,
            details={"proof": "singular configuration"},
        )

    def _floors(self) -> FloatArray:
        if self.baseline is None:
            return self.lower_bounds
        return np.maximum(self.lower_bounds, self.baseline)

    def _common_constraints(self, x: cp.Variable, u: FloatArray) -> list[cp.Constraint]:
        """Lower bounds, caps and shared motors on ``tau = u x``, each row divided by its
        right-hand side's scale."""
        constraints: list[cp.Constraint] = [x >= self.lower_bounds / u]
        capped = np.flatnonzero(np.isfinite(self.caps))
        if capped.size:
            constraints.append(x[capped] <= self.caps[capped] / u[capped])
        motor = u / self.limits.gear_ratios
        for group in self.shared_motors:
            first = group[0]
            for other in group[1:]:
                constraints.append(x[other] * (motor[other] / motor[first]) == x[first])
        return constraints

    def _budget_constraints(
        self, x: cp.Variable, u: FloatArray, weights: FloatArray, budget: float | cp.Parameter
    ) -> list[cp.Constraint]:
        """``tau`` at least the baseline, and at most ``budget`` of ``weights @ (tau -
        baseline)`` spent (divided by the total weight)."""
        assert self.baseline is not None
        spend = weights * u
        total = float(np.sum(spend))
        return [
            x >= self.baseline / u,
            (spend / total) @ x <= (budget + float(weights @ self.baseline)) / total,
        ]

    def _cost_objective(self, x: cp.Variable, u: FloatArray) -> cp.Minimize:
        """The cost of ``tau = u x``, divided by the cost of ``u``."""
        import cvxpy as cp

        weights = self.cost * u
        return cp.Minimize((weights / np.sum(weights)) @ x)
