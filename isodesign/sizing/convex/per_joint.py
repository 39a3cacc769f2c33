"""Convex actuator sizing (cvxpy + Clarabel): minimum cost, maximum scale under a budget, Pareto.

The design variable is the symmetric joint-side torque bound ``tau`` (``-tau <= torque <= tau``);
rotor inertias and gear ratios are fixed, so (docs/method.md, *From analysis to sizing*) every
requirement is linear in ``tau`` and in ``(a, b, e^2)``:

.. math::

    \\tau_i \\ge \\pm g_{k,i} + a\\,|r_{v,k,i}| + b\\,|r_{w,k,i}| + e^2 \\lambda^\\pm_{k,i}
    \\quad \\text{for every configuration } k.

``min_cost`` is an LP whose requirement levels are cvxpy parameters (DPP: built once, re-solved
for a Pareto sweep). ``max_scale`` maximises ``t`` with ``(a, b, e^2) = t (a*, b*, e*^2)`` given a
budget (a parameter) on added torque or cost above the robot's own bounds.

The LP is solved on the candidate rows of :mod:`isodesign.sizing.candidate_rows`, divided by each joint's
largest requirement, with violated rows added back until none is; ``infeasible`` needs a proof
from :mod:`isodesign.sizing.convex.closed_form`, which also answers when Clarabel fails (the solver's
statuses go to ``details``); docs/method.md, *Candidate rows, and what proves infeasibility*.
"""

from __future__ import annotations

from typing import Any

import cvxpy as cp
import numpy as np
import pandas as pd

from isodesign.arrays import FloatArray
from isodesign.errors import ConfigError
from isodesign.sizing.candidate_rows import (
    RowSet,
    envelope_rows,
    largest_requirement,
    row_terms,
    row_units,
    violated_rows,
)
from isodesign.sizing.coefficients import RequirementCoefficients, RequirementLevels
from isodesign.sizing.convex import clarabel
from isodesign.sizing.convex.closed_form import FEASIBILITY_TOLERANCE, JointLimits, largest_scale
from isodesign.sizing.outcome.solution import SizingSolution
from isodesign.sizing.problem import SizingProblem, joint_values

ROW_TOLERANCE = 1e-8
"""A row whose requirement exceeds the LP's bound by more than this (relative) is added back."""
MAX_ROUNDS = 20
"""Most LP solves of one call (each adds the violated rows)."""
CLOSED_FORM_AGREEMENT = 1e-6
"""Relative cost difference above which a ``min_cost`` LP optimum is not trusted."""


class ConvexSizing:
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
        self.rows = RowSet.empty()
        self._directions: set[tuple[float, float, float]] = set()
        self._built: dict[tuple, tuple] = {}
        self._min_cost: tuple[cp.Problem, cp.Expression, tuple[cp.Parameter, ...]] | None = None
        self._max_scale: dict[tuple, tuple] = {}

    @classmethod
    def from_problem(
        cls, problem: SizingProblem, coefficients: RequirementCoefficients
    ) -> ConvexSizing:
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

    @property
    def full_rows(self) -> int:
        """Rows of the full LP (two faces per joint and regular configuration)."""
        return 2 * self.regular.count * self.n

    # ----- closed form and proofs ----------------------------------------------------------
    def closed_form(self, levels: RequirementLevels) -> FloatArray:
        """Per joint, the largest required bound over configurations [N*m], with the lower
        bounds and shared-motor groups applied: the min-cost optimum whenever it meets the caps."""
        required = np.max(self.regular.required_symmetric(levels), axis=0, initial=0.0)
        return self.limits.least_bounds(required)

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

    def _proven_infeasible(
        self,
        levels: RequirementLevels,
        diagnosis: tuple[int | None, int | None, str],
        **proof: Any,
    ) -> SizingSolution:
        """``infeasible`` at the joint and configuration of ``diagnosis`` (its message), with
        the ``proof`` recorded in the details."""
        joint, config, message = diagnosis
        return SizingSolution.failure(
            "infeasible", self.n, levels, message, joint=joint, config=config, details=proof
        )

    def diagnose(self, levels: RequirementLevels) -> tuple[int | None, int | None, str]:
        """The joint (1-based) and configuration whose requirement exceeds a cap."""
        required = self.regular.required_symmetric(levels)
        joint_need = np.maximum(np.max(required, axis=0, initial=0.0), self.lower_bounds)
        coupled = self.limits.couple(joint_need)
        excess = self.limits.excess(coupled)
        if np.all(excess <= FEASIBILITY_TOLERANCE):
            return None, None, "no single joint's requirement exceeds its cap"
        joint = int(np.argmax(excess))
        driver = self.limits.driver(joint, joint_need)
        config = (
            int(self.regular_ids[int(np.argmax(required[:, driver]))])
            if self.regular.count
            else None
        )
        via = "" if driver == joint else f" through the motor shared with joint {driver + 1}"
        return (
            joint + 1,
            config,
            f"joint {joint + 1} needs {coupled[joint]:.6g} N*m{via} at configuration {config}, "
            f"above its cap of {self.caps[joint]:.6g} N*m",
        )

    # ----- the LP on candidate rows --------------------------------------------------------
    def _add_envelope(self, levels: RequirementLevels) -> None:
        top = max(levels.a, levels.b, levels.e2)
        if top <= 0:
            return
        direction = tuple(round(v / top, 12) for v in (levels.a, levels.b, levels.e2))
        if direction not in self._directions:
            self._directions.add(direction)
            self.rows = self.rows.union(envelope_rows(self.regular, levels))

    def _floors(self) -> FloatArray:
        floors = (
            self.lower_bounds
            if self.baseline is None
            else np.maximum(self.lower_bounds, self.baseline)
        )
        return floors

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

    def _build_min_cost(
        self, levels: RequirementLevels
    ) -> tuple[cp.Problem, cp.Expression, tuple[cp.Parameter, ...]]:
        terms = row_terms(self.regular, self.rows)
        u = row_units(terms, levels, self._floors())
        x = cp.Variable(self.n, name="torque_bound_over_unit")
        tau = cp.multiply(u, x)
        a = cp.Parameter(nonneg=True, name="a")
        b = cp.Parameter(nonneg=True, name="b")
        e2 = cp.Parameter(nonneg=True, name="e2")
        constraints = self._common_constraints(x, u)
        if len(self.rows):
            j = terms["joint"]
            scale = u[j]
            constraints.append(
                x[j]
                >= terms["gravity"] / scale
                + a * (terms["linear"] / scale)
                + b * (terms["angular"] / scale)
                + e2 * (terms["velocity"] / scale)
            )
        weights = self.cost * u
        problem = cp.Problem(cp.Minimize((weights / np.sum(weights)) @ x), constraints)
        return problem, tau, (a, b, e2)

    def _build_max_scale(self, levels: RequirementLevels, weights: FloatArray) -> tuple:
        assert self.baseline is not None
        terms = row_terms(self.regular, self.rows)
        u = row_units(terms, levels, self._floors())
        x = cp.Variable(self.n, name="torque_bound_over_unit")
        tau = cp.multiply(u, x)
        t = cp.Variable(nonneg=True, name="scale")
        budget = cp.Parameter(nonneg=True, name="budget")
        spend = weights * u
        total = float(np.sum(spend))
        constraints = [*self._common_constraints(x, u), x >= self.baseline / u]
        constraints.append((spend / total) @ x <= (budget + float(weights @ self.baseline)) / total)
        if len(self.rows):
            j = terms["joint"]
            slope = (
                levels.a * terms["linear"]
                + levels.b * terms["angular"]
                + levels.e2 * terms["velocity"]
            )
            constraints.append(x[j] >= terms["gravity"] / u[j] + t * (slope / u[j]))
        problem = cp.Problem(cp.Maximize(t), constraints)
        return problem, tau, t, budget

    def _solve_on_rows(self, prepare, levels: RequirementLevels):
        """Solve on the candidate rows, adding violated rows until none is.

        ``prepare()`` returns ``(problem, tau, scale)`` for the current rows with the parameters
        set (``scale`` a variable, or None for 1). Returns ``(problem, bound, scale, wall)`` or
        None, and the attempts made (rows, Clarabel's status, iterations).
        """
        self._add_envelope(levels)
        attempts: list[dict[str, object]] = []
        for _ in range(MAX_ROUNDS):
            problem, tau, scale = prepare()
            wall, error = clarabel.timed_solve(problem)
            stats = problem.solver_stats if error is None else None
            attempts.append(
                {
                    "rows": len(self.rows),
                    "clarabel_status": error or str(problem.status),
                    "iterations": int(stats.num_iters or 0) if stats is not None else 0,
                }
            )
            if error is not None or problem.status not in clarabel.SOLVED or tau.value is None:
                return None, attempts
            bound = np.asarray(tau.value, dtype=float)
            t = 1.0 if scale is None else float(scale.value)
            missing = violated_rows(self.regular, levels, bound, t, ROW_TOLERANCE)
            if not len(missing):
                return (problem, bound, t, wall), attempts
            self.rows = self.rows.union(missing)
        attempts[-1]["clarabel_status"] += f"; rows still violated after {MAX_ROUNDS} rounds"
        return None, attempts

    def _details(self, attempts: list[dict[str, object]], **more: object) -> dict[str, object]:
        return {
            "lp_rows": len(self.rows),
            "full_rows": self.full_rows,
            "lp_attempts": attempts,
            **more,
        }

    # ----- min cost --------------------------------------------------------------------------
    def min_cost(self, levels: RequirementLevels) -> SizingSolution:
        """The cheapest bounds meeting ``levels`` at every configuration."""
        singular = self._singular_problem(levels)
        if singular is not None:
            return singular
        least = self.closed_form(levels)
        if not self.limits.fits(least):
            return self._proven_infeasible(
                levels,
                self.diagnose(levels),
                proof="closed form: the least bound of the joint is above its cap",
                least_bounds=least.tolist(),
            )

        def prepare():
            key = ("min_cost", self.rows.key())
            if key not in self._built:
                self._built[key] = self._build_min_cost(levels)
            self._min_cost = self._built[key]
            problem, tau, (a, b, e2) = self._min_cost
            a.value, b.value, e2.value = levels.a, levels.b, levels.e2
            return problem, tau, None

        solved, attempts = self._solve_on_rows(prepare, levels)
        exact = float(self.cost @ least)
        if solved is not None:
            problem, bound, _, wall = solved
            cost = float(self.cost @ bound)
            gap = abs(cost - exact) / max(abs(exact), 1e-300)
            if gap <= CLOSED_FORM_AGREEMENT or exact == 0.0:
                return clarabel.solved_solution(
                    problem,
                    bound,
                    levels,
                    wall,
                    objective=cost,
                    message="minimum cost bounds found",
                    details=self._details(attempts),
                )
            reason = f"the LP optimum differs from the closed form by {gap:.2g} relative"
        else:
            reason = f"Clarabel returned {attempts[-1]['clarabel_status']}"
        return SizingSolution(
            status="optimal",
            torque_bound=least,
            levels=levels,
            objective=exact,
            message=f"minimum cost bounds from the closed form ({reason})",
            details=self._details(attempts, fallback="closed_form", lp_failure=reason),
        )

    def pareto(self, levels: RequirementLevels, scales: list[float]) -> pd.DataFrame:
        """Requirement scale against cost: ``min_cost`` re-solved (DPP) at ``levels.scaled(s)``."""
        rows = []
        for s in scales:
            solution = self.min_cost(levels.scaled(float(s)))
            row = {
                "scale [-]": float(s),
                "a_iso [m/s^2]": solution.levels.a,
                "b_iso [rad/s^2]": solution.levels.b,
                "e_max [-]": solution.levels.e,
                "cost": solution.objective,
                "status": solution.status,
            }
            for i in range(self.n):
                row[f"torque_bound_{i + 1} [N*m]"] = solution.torque_bound[i]
            rows.append(row)
        return pd.DataFrame(rows)

    # ----- max scale -------------------------------------------------------------------------
    def _least_at_scale(self, levels: RequirementLevels, t: float) -> FloatArray:
        """The least bounds (at least the baseline) meeting ``levels.scaled(t)`` everywhere."""
        assert self.baseline is not None
        need, _, _ = largest_requirement(self.regular, levels, t)
        return self.limits.least_bounds(np.maximum(need, self.baseline))

    def max_scale(
        self, levels: RequirementLevels, budget: float, budget_cost: FloatArray | None = None
    ) -> SizingSolution:
        """The largest ``t`` such that ``levels.scaled(t)`` is met everywhere, adding at most
        ``budget`` of ``budget_cost @ (tau - baseline)`` (ones: added joint-side torque [N*m])."""
        weights, singular = self._budget_weights(levels, budget_cost)
        if singular is not None:
            return singular
        baseline = self.baseline

        def spent(bound: FloatArray) -> float:
            return float(weights @ (bound - baseline))

        slack = FEASIBILITY_TOLERANCE * max(abs(budget), float(weights @ baseline))
        hold = self._least_at_scale(levels, 0.0)
        if not self.limits.fits(hold) or spent(hold) > budget + slack:
            return self._proven_infeasible(
                levels,
                self._diagnose_budget(weights, float(budget)),
                proof="closed form: holding gravity alone breaks a cap or the budget",
            )
        key_levels = (levels.a, levels.b, levels.e2, weights.tobytes())

        def prepare():
            key = (*key_levels, self.rows.key())
            if key not in self._max_scale:
                self._max_scale[key] = self._build_max_scale(levels, weights)
            problem, tau, t, budget_parameter = self._max_scale[key]
            budget_parameter.value = float(budget)
            return problem, tau, t

        solved, attempts = self._solve_on_rows(prepare, levels)
        if solved is not None:
            problem, bound, scale, wall = solved
            return clarabel.solved_solution(
                problem,
                bound,
                levels.scaled(max(scale, 0.0)),
                wall,
                scale=scale,
                objective=scale,
                message="maximum requirement scale found",
                details=self._details(attempts),
            )
        reason = f"Clarabel returned {attempts[-1]['clarabel_status']}"

        def feasible(t: float) -> bool:
            bound = self._least_at_scale(levels, t)
            return self.limits.fits(bound) and spent(bound) <= budget + slack

        scale = largest_scale(feasible)
        if not np.isfinite(scale):
            return SizingSolution.failure(
                "solver_error",
                self.n,
                levels,
                f"the scale is unbounded: the requirements cost nothing ({reason})",
                details=self._details(attempts),
            )
        return SizingSolution(
            status="optimal",
            torque_bound=self._least_at_scale(levels, scale),
            levels=levels.scaled(scale),
            scale=scale,
            objective=scale,
            message=f"maximum requirement scale by bisection on the exact envelope ({reason})",
            details=self._details(attempts, fallback="bisection", lp_failure=reason),
        )

    def _diagnose_budget(
        self, weights: FloatArray, budget: float
    ) -> tuple[int | None, int | None, str]:
        assert self.baseline is not None
        hold = np.abs(self.regular.gravity)
        need = self.limits.least_bounds(
            np.maximum(np.max(hold, axis=0, initial=0.0), self.baseline)
        )
        over_cap = self.limits.excess(need)
        if np.any(over_cap > FEASIBILITY_TOLERANCE):
            joint = int(np.argmax(over_cap))
        else:
            joint = int(np.argmax(weights * (need - self.baseline)))
        config = (
            int(self.regular_ids[int(np.argmax(hold[:, joint]))]) if self.regular.count else None
        )
        spent = float(weights @ (need - self.baseline))
        return (
            joint + 1,
            config,
            f"holding gravity alone needs {need[joint]:.6g} N*m at joint {joint + 1} "
            f"(configuration {config}); the budget {budget:.6g} cannot cover {spent:.6g} "
            "or a cap is below it",
        )
