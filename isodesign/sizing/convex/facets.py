"""Convex sizing when faces couple joints: a redundant arm, or a task with fewer components.

Each face of the zonotope (:mod:`isodesign.analysis.faces`) saturates several actuators, with
coupling ``c_k = h . b_k``; with symmetric bounds ``tau`` it offers ``sum_k |c_k| tau_k`` against
the requirement, so the rows of the LP read, for every configuration and face,

.. math::

    \\sum_k |c_k| \\tau_k \\ge \\pm \\gamma + a |h_v| + b |h_\\omega| + e^2 \\lambda^\\pm,

still linear in ``tau`` and in ``(a, b, e^2)``: the same LP as :mod:`isodesign.sizing.convex.per_joint`,
whose per-joint shortcuts (candidate envelope, closed form) do not apply. Every row is posed
(each divided by the size of its own left-hand side); caps, lower bounds, shared motors and
the objective are those every convex sizing shares
(:class:`~isodesign.sizing.convex.linear_sizing.LinearSizing`).
"""

from __future__ import annotations

import cvxpy as cp
import numpy as np

from isodesign.arrays import FloatArray
from isodesign.sizing.coefficients import RequirementLevels
from isodesign.sizing.convex import clarabel
from isodesign.sizing.convex.linear_sizing import Diagnosis, LinearSizing
from isodesign.sizing.outcome.solution import FOUND, SizingSolution

COUPLED_FACES = (
    "no design within the caps and budget meets the requirements; the faces of this task "
    "couple several joints each, so no single joint is responsible"
)


class FacetSizing(LinearSizing):
    """The sizing LPs on coefficients whose faces couple joints (every row posed; arguments of
    :class:`LinearSizing`). It has no per-joint closed form."""

    def diagnose(self, levels: RequirementLevels) -> Diagnosis:
        """No single joint: the faces couple several (:data:`COUPLED_FACES`)."""
        return None, None, COUPLED_FACES

    def _units(self, levels: RequirementLevels) -> FloatArray:
        """Per joint, its largest share of a requirement [N*m] (the variable's unit)."""
        c = self.regular
        size = np.abs(c.gravity) + levels.a * c.linear + levels.b * c.angular
        size = (
            size
            + c.wrench_torque(levels)
            + levels.e2 * np.maximum(c.velocity_upper, c.velocity_lower)
        )
        assert c.coupling is not None
        share = np.max(size[:, :, None] * np.abs(c.coupling), axis=(0, 1), initial=0.0)
        unit = np.maximum(share, self._floors())
        top = float(np.max(unit, initial=0.0))
        return np.maximum(unit, 1e-9 * top) if top > 0 else np.ones(self.n)

    def _facet_rows(
        self, x: cp.Variable, u: FloatArray, a, b, e2, f=0.0, m=0.0
    ) -> list[cp.Constraint]:
        """Both faces of every (configuration, face) pair, each over its offered torque's size
        (``f``, ``m``: the force and moment, when the wrench is attached)."""
        c = self.regular
        assert c.coupling is not None
        offered = np.abs(c.coupling).reshape(-1, self.n) * u
        scale = offered.sum(axis=1)
        present = scale > 0.0  # a face no torque reaches (zero coupling) lies at infinity
        offered, scale = offered[present], scale[present]
        lhs = (offered / scale[:, None]) @ x
        gravity = c.gravity.reshape(-1)[present] / scale
        linear, angular = c.linear.reshape(-1)[present], c.angular.reshape(-1)[present]
        common = a * (linear / scale) + b * (angular / scale)
        if c.force is not None and c.moment is not None:
            force, moment = c.force.reshape(-1)[present], c.moment.reshape(-1)[present]
            common = common + f * (force / scale) + m * (moment / scale)
        return [
            lhs >= gravity + common + e2 * (c.velocity_upper.reshape(-1)[present] / scale),
            lhs >= -gravity + common + e2 * (c.velocity_lower.reshape(-1)[present] / scale),
        ]

    def _holding_rows(self, x: cp.Variable, u: FloatArray, f, m) -> list[cp.Constraint]:
        """Each joint holds the wrench at rest, ``tau_i >= |g_i| + F |J_v[:, i]| + M
        |J_w[:, i]|`` at every configuration, over the variable's unit (``f``, ``m``: the
        force and moment, parameters or affine in the budget form's scale)."""
        h = self.regular.holding
        if h is None:
            return []
        count = h.shape[0]
        tau = np.ones((count, 1)) @ cp.reshape(x, (1, self.n), order="C")
        return [tau >= np.abs(h[..., 0]) / u + f * (h[..., 1] / u) + m * (h[..., 2] / u)]

    def _solution(self, problem: cp.Problem, tau: cp.Expression, levels, **found) -> SizingSolution:
        wall, error = clarabel.timed_solve(problem)
        status = "solver_error" if error is not None else clarabel.solved_status(problem)
        if status not in FOUND:
            message = error or (COUPLED_FACES if status == "infeasible" else str(problem.status))
            return SizingSolution.failure(status, self.n, levels, message)
        return clarabel.solved_solution(
            problem,
            np.asarray(tau.value, dtype=float),
            found.pop("levels", levels),
            wall,
            status,
            details={"rows": 2 * self.regular.count * self.regular.gravity.shape[1]},
            **found,
        )

    def min_cost(self, levels: RequirementLevels) -> SizingSolution:
        """The cheapest bounds meeting ``levels`` at every configuration and face."""
        singular = self._singular_problem(levels)
        if singular is not None:
            return singular
        if self._min_cost is None:
            u = self._units(levels)
            x = cp.Variable(self.n, name="torque_bound_over_unit")
            a, b, e2, f, m = (cp.Parameter(nonneg=True, name=k) for k in ("a", "b", "e2", "f", "m"))
            constraints = self._common_constraints(x, u)
            if self.regular.count:
                constraints += self._facet_rows(x, u, a, b, e2, f, m)
                constraints += self._holding_rows(x, u, f, m)
            problem = cp.Problem(self._cost_objective(x, u), constraints)
            self._min_cost = (problem, cp.multiply(u, x), (a, b, e2, f, m))
        problem, tau, (a, b, e2, f, m) = self._min_cost
        a.value, b.value, e2.value = levels.a, levels.b, levels.e2
        f.value, m.value = levels.f, levels.m
        solution = self._solution(problem, tau, levels, message="minimum cost bounds found")
        if solution.found:
            return SizingSolution(
                **{**vars(solution), "objective": float(self.cost @ solution.torque_bound)}
            )
        return solution

    def max_scale(
        self, levels: RequirementLevels, budget: float, budget_cost: FloatArray | None = None
    ) -> SizingSolution:
        """The largest ``t`` such that ``levels.scaled(t)`` is met everywhere within ``budget``."""
        weights, singular = self._budget_weights(levels, budget_cost)
        if singular is not None:
            return singular
        u = self._units(levels)
        x = cp.Variable(self.n, name="torque_bound_over_unit")
        t = cp.Variable(nonneg=True, name="scale")
        constraints = [
            *self._common_constraints(x, u),
            *self._budget_constraints(x, u, weights, budget),
        ]
        if self.regular.count:
            constraints += self._facet_rows(
                x, u, t * levels.a, t * levels.b, t * levels.e2, t * levels.f, t * levels.m
            )
            constraints += self._holding_rows(x, u, t * levels.f, t * levels.m)
        problem = cp.Problem(cp.Maximize(t), constraints)
        solution = self._solution(problem, cp.multiply(u, x), levels)
        if not solution.found:
            return solution
        assert t.value is not None
        scale = float(t.value)
        return SizingSolution(
            **{
                **vars(solution),
                "levels": levels.scaled(max(scale, 0.0)),
                "scale": scale,
                "objective": scale,
                "message": "maximum requirement scale found",
            }
        )
