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
"""

from __future__ import annotations

import time
import warnings

import cvxpy as cp
import numpy as np
import pandas as pd

from isodesign.description.robot import FloatArray
from isodesign.errors import ConfigError
from isodesign.sizing.problem import SizingProblem, joint_values
from isodesign.sizing.requirements import RequirementCoefficients, RequirementLevels
from isodesign.sizing.solution import ConvexSolution

SOLVER_SETTINGS = {"tol_gap_abs": 1e-10, "tol_gap_rel": 1e-10, "tol_feas": 1e-10}
"""Clarabel tolerances (tighter than its defaults: the tests compare bounds to 1e-6 relative)."""

FEASIBILITY_TOLERANCE = 1e-9
"""Relative slack under which a closed-form requirement counts as exceeding a cap."""


def _timed_solve(problem: cp.Problem) -> tuple[float, str | None]:
    """Solve with Clarabel: the wall time [s] and, if Clarabel raised, why."""
    start = time.perf_counter()
    try:
        problem.solve(solver=cp.CLARABEL, **SOLVER_SETTINGS)
    except cp.SolverError as error:
        return time.perf_counter() - start, f"Clarabel failed: {error}"
    return time.perf_counter() - start, None


def _status(problem: cp.Problem) -> str:
    if problem.status == cp.OPTIMAL:
        return "optimal"
    if problem.status == cp.OPTIMAL_INACCURATE:
        warnings.warn("Clarabel returned an inaccurate solution", RuntimeWarning, stacklevel=3)
        return "optimal_inaccurate"
    if problem.status in (cp.INFEASIBLE, cp.INFEASIBLE_INACCURATE):
        return "infeasible"
    return "solver_error"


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
    ):
        n = coefficients.dof
        self.coefficients = coefficients
        self.regular = coefficients.take(~coefficients.singular)
        self.n = n
        self.gear_ratios = np.abs(np.asarray(gear_ratios, dtype=float))
        self.cost = np.ones(n) if cost is None else np.asarray(cost, dtype=float)
        self.caps = joint_values(caps, n, np.inf)
        self.lower_bounds = joint_values(lower_bounds, n, 0.0)
        self.shared_motors = tuple(tuple(g) for g in shared_motors)
        self.baseline = None if baseline is None else np.asarray(baseline, dtype=float)
        # Joint torques differ by orders of magnitude: solve for tau / unit (well scaled).
        r = self.regular
        typical = np.abs(r.gravity) + r.linear + r.angular + r.velocity_upper + r.velocity_lower
        reference = np.median(typical, axis=0) if r.count else np.ones(n)
        if self.baseline is not None:
            reference = np.maximum(reference, self.baseline)
        top = float(np.max(reference)) if np.all(np.isfinite(reference)) else 1.0
        self.unit = np.maximum(reference, 1e-6 * top) if top > 0 else np.ones(n)
        self._min_cost: tuple[cp.Problem, cp.Expression, tuple[cp.Parameter, ...]] | None = None
        self._max_scale: dict[tuple[float, float, float, bytes], tuple] = {}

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
        )

    # ----- closed form and diagnosis -------------------------------------------------------
    def closed_form(self, levels: RequirementLevels) -> FloatArray:
        """Per joint, the largest required bound over configurations [N*m], with the lower
        bounds and shared-motor groups applied (the min-cost optimum when no cap binds)."""
        required = np.max(self.regular.required_symmetric(levels), axis=0, initial=0.0)
        return self._couple(np.maximum(required, self.lower_bounds))

    def _couple(self, required: FloatArray) -> FloatArray:
        bound = required.copy()
        for group in self.shared_motors:
            index = list(group)
            motor = np.max(required[index] / self.gear_ratios[index])
            bound[index] = motor * self.gear_ratios[index]
        return bound

    def _singular_problem(self, levels: RequirementLevels) -> ConvexSolution | None:
        if not np.any(self.coefficients.singular):
            return None
        config = int(np.flatnonzero(self.coefficients.singular)[0])
        return self._failure(
            "infeasible",
            levels,
            f"configuration {config} is kinematically singular: no finite torque gives an "
            "isotropic acceleration or speed there (remove it from the study)",
            None,
            config,
        )

    def diagnose(self, levels: RequirementLevels) -> tuple[int | None, int | None, str]:
        """The joint (1-based) and configuration (0-based) whose requirement exceeds a cap."""
        required = self.regular.required_symmetric(levels)
        configs = np.flatnonzero(~self.coefficients.singular)
        joint_need = np.maximum(np.max(required, axis=0, initial=0.0), self.lower_bounds)
        coupled = self._couple(joint_need)
        excess = _relative_excess(coupled, self.caps)
        if np.all(excess <= FEASIBILITY_TOLERANCE):
            return None, None, "no single joint's requirement exceeds its cap"
        joint = int(np.argmax(excess))
        driver = joint
        for group in self.shared_motors:
            if joint in group:
                index = list(group)
                driver = index[int(np.argmax(joint_need[index] / self.gear_ratios[index]))]
        config = int(configs[int(np.argmax(required[:, driver]))]) if configs.size else None
        via = "" if driver == joint else f" through the motor shared with joint {driver + 1}"
        return (
            joint + 1,
            config,
            f"joint {joint + 1} needs {coupled[joint]:.6g} N*m{via} at configuration {config}, "
            f"above its cap of {self.caps[joint]:.6g} N*m",
        )

    def _failure(
        self,
        status: str,
        levels: RequirementLevels,
        message: str,
        joint: int | None,
        config: int | None,
    ) -> ConvexSolution:
        return ConvexSolution.failure(status, self.n, levels, message, joint=joint, config=config)

    # ----- min cost --------------------------------------------------------------------------
    def _build_min_cost(self) -> tuple[cp.Problem, cp.Expression, tuple[cp.Parameter, ...]]:
        c = self.regular
        x = cp.Variable(self.n, name="torque_bound_over_unit")
        tau = cp.multiply(self.unit, x)
        a = cp.Parameter(nonneg=True, name="a")
        b = cp.Parameter(nonneg=True, name="b")
        e2 = cp.Parameter(nonneg=True, name="e2")
        constraints = self._common_constraints(tau)
        if c.count:
            u = self.unit
            rows = np.ones((c.count, 1)) @ cp.reshape(x, (1, self.n), order="C")
            constraints += [
                rows
                >= c.gravity / u
                + a * (c.linear / u)
                + b * (c.angular / u)
                + e2 * (c.velocity_upper / u),
                rows
                >= -c.gravity / u
                + a * (c.linear / u)
                + b * (c.angular / u)
                + e2 * (c.velocity_lower / u),
            ]
        problem = cp.Problem(cp.Minimize(self.cost @ tau), constraints)
        return problem, tau, (a, b, e2)

    def _common_constraints(self, tau: cp.Expression) -> list[cp.Constraint]:
        constraints: list[cp.Constraint] = [tau >= self.lower_bounds]
        capped = np.isfinite(self.caps)
        if np.any(capped):
            constraints.append(tau[np.flatnonzero(capped)] <= self.caps[capped])
        for group in self.shared_motors:
            first = group[0]
            for other in group[1:]:
                constraints.append(
                    tau[other] / self.gear_ratios[other] == tau[first] / self.gear_ratios[first]
                )
        return constraints

    def min_cost(self, levels: RequirementLevels) -> ConvexSolution:
        """The cheapest bounds meeting ``levels`` at every configuration."""
        singular = self._singular_problem(levels)
        if singular is not None:
            return singular
        if self._min_cost is None:
            self._min_cost = self._build_min_cost()
        problem, tau, (a, b, e2) = self._min_cost
        a.value, b.value, e2.value = levels.a, levels.b, levels.e2
        wall, error = _timed_solve(problem)
        if error is not None:
            return self._failure("solver_error", levels, error, None, None)
        status = _status(problem)
        if status == "infeasible" or status == "solver_error":
            joint, config, message = self.diagnose(levels)
            return self._failure(status, levels, message, joint, config)
        stats = problem.solver_stats
        return ConvexSolution(
            status=status,
            torque_bound=np.asarray(tau.value, dtype=float),
            levels=levels,
            objective=float(problem.value),
            iterations=int(stats.num_iters or 0),
            solve_time=float(stats.solve_time or 0.0),
            wall_time=wall,
            message="minimum cost bounds found",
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
    def max_scale(
        self, levels: RequirementLevels, budget: float, budget_cost: FloatArray | None = None
    ) -> ConvexSolution:
        """The largest ``t`` such that ``levels.scaled(t)`` is met everywhere, adding at most
        ``budget`` of ``budget_cost @ (tau - baseline)`` (ones: added joint-side torque [N*m])."""
        if self.baseline is None:
            raise ConfigError("max_scale needs the baseline bounds (the robot's own)")
        singular = self._singular_problem(levels)
        if singular is not None:
            return singular
        weights = np.ones(self.n) if budget_cost is None else np.asarray(budget_cost, dtype=float)
        key = (levels.a, levels.b, levels.e2, weights.tobytes())
        if key not in self._max_scale:
            self._max_scale[key] = self._build_max_scale(levels, weights)
        problem, tau, t, budget_parameter = self._max_scale[key]
        budget_parameter.value = float(budget)
        wall, error = _timed_solve(problem)
        if error is not None:
            return self._failure("solver_error", levels, error, None, None)
        status = _status(problem)
        if problem.status in (cp.UNBOUNDED, cp.UNBOUNDED_INACCURATE):
            return self._failure(
                "solver_error",
                levels,
                "the scale is unbounded: the requirements cost nothing",
                None,
                None,
            )
        if not (status == "optimal" or status == "optimal_inaccurate"):
            joint, config, message = self._diagnose_budget(weights, float(budget))
            return self._failure(status, levels, message, joint, config)
        scale = float(t.value)
        stats = problem.solver_stats
        return ConvexSolution(
            status=status,
            torque_bound=np.asarray(tau.value, dtype=float),
            levels=levels.scaled(max(scale, 0.0)),
            scale=scale,
            objective=scale,
            iterations=int(stats.num_iters or 0),
            solve_time=float(stats.solve_time or 0.0),
            wall_time=wall,
            message="maximum requirement scale found",
        )

    def _build_max_scale(self, levels: RequirementLevels, weights: FloatArray) -> tuple:
        c = self.regular
        u = self.unit
        x = cp.Variable(self.n, name="torque_bound_over_unit")
        tau = cp.multiply(u, x)
        t = cp.Variable(nonneg=True, name="scale")
        budget = cp.Parameter(nonneg=True, name="budget")
        assert self.baseline is not None
        constraints = [*self._common_constraints(tau), tau >= self.baseline]
        constraints.append(weights @ (tau - self.baseline) <= budget)
        if c.count:
            rows = np.ones((c.count, 1)) @ cp.reshape(x, (1, self.n), order="C")
            constraints += [
                rows >= c.gravity / u + t * (c.dynamic_upper(levels) / u),
                rows >= -c.gravity / u + t * (c.dynamic_lower(levels) / u),
            ]
        problem = cp.Problem(cp.Maximize(t), constraints)
        return problem, tau, t, budget

    def _diagnose_budget(
        self, weights: FloatArray, budget: float
    ) -> tuple[int | None, int | None, str]:
        assert self.baseline is not None
        hold = np.abs(self.regular.gravity)
        configs = np.flatnonzero(~self.coefficients.singular)
        need = self._couple(
            np.maximum(
                np.max(hold, axis=0, initial=0.0), np.maximum(self.baseline, self.lower_bounds)
            )
        )
        over_cap = _relative_excess(need, self.caps)
        if np.any(over_cap > FEASIBILITY_TOLERANCE):
            joint = int(np.argmax(over_cap))
        else:
            joint = int(np.argmax(weights * (need - self.baseline)))
        config = int(configs[int(np.argmax(hold[:, joint]))]) if configs.size else None
        spent = float(weights @ (need - self.baseline))
        return (
            joint + 1,
            config,
            f"holding gravity alone needs {need[joint]:.6g} N*m at joint {joint + 1} "
            f"(configuration {config}); the budget {budget:.6g} cannot cover {spent:.6g} "
            "or a cap is below it",
        )


def _relative_excess(need: FloatArray, caps: FloatArray) -> FloatArray:
    """``(need - cap) / cap`` where a cap is set, ``-inf`` elsewhere."""
    finite = np.isfinite(caps)
    excess = np.full(need.shape, -np.inf)
    excess[finite] = (need[finite] - caps[finite]) / np.maximum(caps[finite], 1e-300)
    return excess
