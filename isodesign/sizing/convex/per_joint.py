"""Convex actuator sizing (cvxpy + Clarabel): minimum cost, maximum scale under a budget, Pareto.

The design variable is the symmetric joint-side torque bound ``tau`` (``-tau <= torque <= tau``);
rotor inertias and gear ratios are fixed, so (docs/method.md, *From analysis to sizing*) every
requirement is linear in ``tau`` and in ``(a, b, e^2)``:

.. math::

    \\tau_i \\ge \\pm g_{k,i} + a\\,|r_{v,k,i}| + b\\,|r_{w,k,i}| + e^2 \\lambda^\\pm_{k,i}
    \\quad \\text{for every configuration } k.

``min_cost`` separates: every row involves one joint, the costs are positive and the only
coupling (a shared motor) is an equality, so its optimum is the componentwise least feasible
point, each joint's largest requirement raised to its lower bound and motor group
(:mod:`isodesign.sizing.convex.closed_form`); it is computed without a solver, so a study
sizing for least cost does not import cvxpy. :meth:`ConvexSizing.lp_min_cost` poses the same
problem as an LP in cvxpy (the requirement levels are parameters, DPP) and solves it with
Clarabel: the independent check of the closed form. ``max_scale`` couples the joints through
the budget: it maximises ``t`` with ``(a, b, e^2) = t (a*, b*, e*^2)`` given a budget (a
parameter) on added torque or cost above the robot's own bounds, an LP solved with Clarabel.

The LPs are solved on the candidate rows of :mod:`isodesign.sizing.candidate_rows`, divided by
each joint's largest requirement, with violated rows added back until none is; ``infeasible``
needs a proof from :mod:`isodesign.sizing.convex.closed_form`, which also answers when Clarabel
fails (the solver's statuses go to ``details``); docs/method.md, *Candidate rows, and what
proves infeasibility*. cvxpy is imported by the first LP built, not with this module.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.sizing.candidate_rows import (
    RowSet,
    envelope_rows,
    largest_requirement,
    row_terms,
    row_units,
    violated_rows,
)
from isodesign.sizing.coefficients import RequirementCoefficients, RequirementLevels
from isodesign.sizing.convex.closed_form import FEASIBILITY_TOLERANCE, largest_scale
from isodesign.sizing.convex.linear_sizing import Diagnosis, LinearSizing
from isodesign.sizing.outcome.shortfall import coefficient_terms
from isodesign.sizing.outcome.solution import SizingSolution

if TYPE_CHECKING:
    import cvxpy as cp

ROW_TOLERANCE = 1e-8
"""A row whose requirement exceeds the LP's bound by more than this (relative) is added back."""
MAX_ROUNDS = 20
"""Most LP solves of one call (each adds the violated rows)."""
CLOSED_FORM_AGREEMENT = 1e-6
"""Relative cost difference above which an ``lp_min_cost`` optimum is not trusted."""
CLOSED_FORM = "closed form (each joint's largest requirement; no solver)"
"""The ``solver`` run.json names for a ``min_cost`` answered by the closed form."""


class ConvexSizing(LinearSizing):
    """The sizing LPs when every requirement row involves one joint: solved on the candidate
    rows, with a closed form (see the module docstring; arguments of :class:`LinearSizing`)."""

    def __init__(self, coefficients: RequirementCoefficients, **limits: Any):
        super().__init__(coefficients, **limits)
        self.rows = RowSet.empty()
        self._directions: set[tuple[float, ...]] = set()
        self._built: dict[tuple, tuple] = {}
        self._max_scale: dict[tuple, tuple] = {}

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

    def _proven_infeasible(
        self,
        levels: RequirementLevels,
        diagnosis: Diagnosis,
        **proof: Any,
    ) -> SizingSolution:
        """``infeasible`` at the joint and configuration of ``diagnosis`` (its message), with
        the ``proof`` recorded in the details."""
        joint, config, message = diagnosis
        return SizingSolution.failure(
            "infeasible", self.n, levels, message, joint=joint, config=config, details=proof
        )

    def diagnose(self, levels: RequirementLevels) -> Diagnosis:
        """The joint (1-based) and configuration whose requirement exceeds a cap."""
        required = self.regular.required_symmetric(levels)
        joint_need = np.maximum(np.max(required, axis=0, initial=0.0), self.lower_bounds)
        coupled = self.limits.couple(joint_need)
        excess = self.limits.excess(coupled)
        if np.all(excess <= FEASIBILITY_TOLERANCE):
            return None, None, "no single joint's requirement exceeds its cap"
        joint = int(np.argmax(excess))
        driver = self.limits.driver(joint, joint_need)
        via = "" if driver == joint else f" through the motor shared with joint {driver + 1}"
        cap = f"above its cap of {self.caps[joint]:.6g} N*m"
        if not self.regular.count or np.max(required[:, driver]) < self.lower_bounds[driver]:
            floor = f"joint {joint + 1} needs {coupled[joint]:.6g} N*m{via} (its lower bound)"
            return joint + 1, None, f"{floor}, {cap}"
        row = int(np.argmax(required[:, driver]))
        config = int(self.regular_ids[row])
        terms = coefficient_terms(self.regular, levels, row, driver).text()
        return (
            joint + 1,
            config,
            f"joint {joint + 1} needs {coupled[joint]:.6g} N*m{via} at configuration {config}, "
            f"{terms}, {cap}",
        )

    # ----- the LP on candidate rows --------------------------------------------------------
    def _add_envelope(self, levels: RequirementLevels) -> None:
        direction = levels.direction()
        if max(direction) <= 0:
            return
        if direction not in self._directions:
            self._directions.add(direction)
            self.rows = self.rows.union(envelope_rows(self.regular, levels))

    def _build_min_cost(
        self, levels: RequirementLevels
    ) -> tuple[cp.Problem, cp.Expression, tuple[cp.Parameter, ...]]:
        import cvxpy as cp

        terms = row_terms(self.regular, self.rows)
        u = row_units(terms, levels, self._floors())
        x = cp.Variable(self.n, name="torque_bound_over_unit")
        tau = cp.multiply(u, x)
        a = cp.Parameter(nonneg=True, name="a")
        b = cp.Parameter(nonneg=True, name="b")
        e2 = cp.Parameter(nonneg=True, name="e2")
        f = cp.Parameter(nonneg=True, name="f")
        m = cp.Parameter(nonneg=True, name="m")
        constraints = self._common_constraints(x, u)
        if len(self.rows):
            j = terms["joint"]
            scale = u[j]
            constraints.append(
                x[j]
                >= terms["gravity"] / scale
                + a * (terms["linear"] / scale)
                + b * (terms["angular"] / scale)
                + f * (terms["force"] / scale)
                + m * (terms["moment"] / scale)
                + e2 * (terms["velocity"] / scale)
            )
        problem = cp.Problem(self._cost_objective(x, u), constraints)
        return problem, tau, (a, b, e2, f, m)

    def _build_max_scale(self, levels: RequirementLevels, weights: FloatArray) -> tuple:
        import cvxpy as cp

        assert self.baseline is not None
        terms = row_terms(self.regular, self.rows)
        u = row_units(terms, levels, self._floors())
        x = cp.Variable(self.n, name="torque_bound_over_unit")
        tau = cp.multiply(u, x)
        t = cp.Variable(nonneg=True, name="scale")
        budget = cp.Parameter(nonneg=True, name="budget")
        constraints = [
            *self._common_constraints(x, u),
            *self._budget_constraints(x, u, weights, budget),
        ]
        if len(self.rows):
            j = terms["joint"]
            slope = (
                levels.a * terms["linear"]
                + levels.b * terms["angular"]
                + levels.f * terms["force"]
                + levels.m * terms["moment"]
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
        from isodesign.sizing.convex import clarabel

        self._add_envelope(levels)
        attempts: list[dict[str, Any]] = []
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

    def _details(self, attempts: list[dict[str, Any]], **more: object) -> dict[str, object]:
        return {
            "lp_rows": len(self.rows),
            "full_rows": self.full_rows,
            "lp_attempts": attempts,
            **more,
        }

    # ----- min cost --------------------------------------------------------------------------
    def _min_cost_verdict(
        self, levels: RequirementLevels
    ) -> tuple[FloatArray, SizingSolution | None]:
        """The closed form at ``levels`` and, when there is no design, the proven answer."""
        singular = self._singular_problem(levels)
        if singular is not None:
            return np.full(self.n, np.nan), singular
        least = self.closed_form(levels)
        if not self.limits.fits(least):
            return least, self._proven_infeasible(
                levels,
                self.diagnose(levels),
                proof="closed form: the least bound of the joint is above its cap",
                least_bounds=least.tolist(),
            )
        return least, None

    def min_cost(self, levels: RequirementLevels) -> SizingSolution:
        """The cheapest bounds meeting ``levels`` at every configuration: the closed form (the
        module docstring), which :meth:`lp_min_cost` reaches through cvxpy and Clarabel."""
        least, verdict = self._min_cost_verdict(levels)
        if verdict is not None:
            return verdict
        return SizingSolution(
            status="optimal",
            torque_bound=least,
            levels=levels,
            objective=float(self.cost @ least),
            message="minimum cost bounds found (closed form)",
            details={"solver": CLOSED_FORM, "lp_rows": 0, "full_rows": self.full_rows},
        )

    def lp_min_cost(self, levels: RequirementLevels) -> SizingSolution:
        """:meth:`min_cost` as an LP on the candidate rows, built in cvxpy (DPP: re-solved at
        new levels without rebuilding) and solved with Clarabel; its optimum is kept if it
        agrees with the closed form to :data:`CLOSED_FORM_AGREEMENT`, the closed form otherwise
        (with the reason in ``details``)."""
        least, verdict = self._min_cost_verdict(levels)
        if verdict is not None:
            return verdict

        def prepare():
            key = ("min_cost", self.rows.key())
            if key not in self._built:
                self._built[key] = self._build_min_cost(levels)
            self._min_cost = self._built[key]
            problem, tau, (a, b, e2, f, m) = self._min_cost
            a.value, b.value, e2.value = levels.a, levels.b, levels.e2
            f.value, m.value = levels.f, levels.m
            return problem, tau, None

        solved, attempts = self._solve_on_rows(prepare, levels)
        exact = float(self.cost @ least)
        if solved is not None:
            from isodesign.sizing.convex import clarabel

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

    # ----- max scale -------------------------------------------------------------------------
    def _least_at_scale(self, levels: RequirementLevels, t: float) -> FloatArray:
        """The least bounds (at least the baseline) meeting ``levels.scaled(t)`` everywhere."""
        assert self.baseline is not None
        need, _, _ = largest_requirement(self.regular, levels, t)
        return self.limits.least_bounds(np.maximum(need, self.baseline))

    def max_scale(
        self, levels: RequirementLevels, budget: float, budget_cost: FloatArray | None = None
    ) -> SizingSolution:
        """The largest scale within ``budget`` (:meth:`LinearSizing.max_scale`)."""
        weights, singular = self._budget_weights(levels, budget_cost)
        if singular is not None:
            return singular
        baseline = self.baseline
        assert baseline is not None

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
        key_levels = (levels.a, levels.b, levels.e2, levels.f, levels.m, weights.tobytes())

        def prepare():
            key = (*key_levels, self.rows.key())
            if key not in self._max_scale:
                self._max_scale[key] = self._build_max_scale(levels, weights)
            problem, tau, t, budget_parameter = self._max_scale[key]
            budget_parameter.value = float(budget)
            return problem, tau, t

        solved, attempts = self._solve_on_rows(prepare, levels)
        if solved is not None:
            from isodesign.sizing.convex import clarabel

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

    def _diagnose_budget(self, weights: FloatArray, budget: float) -> Diagnosis:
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
            f"at configuration {config}; the budget {budget:.6g} cannot cover {spent:.6g} "
            "or a cap is below it",
        )
