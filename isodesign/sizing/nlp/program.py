"""Nonlinear actuator sizing (CasADi + IPOPT): motors, gear ratios and carried motor masses.

Variables per joint: the motor-side rated torque ``m_i`` [N*m] and the gear ratio ``|G_i|``.
The joint-side bound is ``tau_i = |G_i| m_i``; the rotor inertia ``J_i(m_i)`` and motor mass
``M_i(m_i)`` follow the motor family (:mod:`isodesign.sizing.nlp.motors`); the reflected inertia
``d_i = G_i^2 J_i`` and the mass motor i+1 adds to link i enter the dynamics through the exact
affine basis of :mod:`isodesign.sizing.affine`. Constraints, for every configuration ``k``,
joint ``i`` and face (docs/method.md, *Motors that grow, and gears*):

.. math::

    \\tau_i \\mp g_{k,i}(\\pi) - a |r_{v,k,i}(\\pi)| - b |r_{w,k,i}(\\pi)|
    - e^2 \\lambda^\\pm(\\hat Q_{k,i}(\\pi)) \\ge 0,

and the joint-speed limit: every operational speed ``|W^1/2 theta| <= e`` needs joint speeds
``|(J^-1 theta)_i| <= omega_max,i / |G_i|``, i.e. ``|G_i| <= omega_max,i / (e max_k
|(J^-1 W^-1/2)_{k,i}|)`` — a bound on the gear ratio.

``lambda_max`` of a 6x6 is not differentiable where eigenvalues cross, so IPOPT never sees it:
``lambda_max(Q(pi)) = max_|u|=1 u^T Q(pi) u`` is a maximum of functions affine in ``pi``, and
the NLP uses *eigenvector cuts* ``u^T Q(pi) u`` (plus the cut 0 for ``max(., 0)``) with ``u`` the
extreme eigenvectors at earlier iterates — an outer approximation that is exact at the
eigenvectors and tightens each round (Kelley's cutting planes). Each outer round also adds the
configurations that are near-active or violated (an active set), so large studies stay small
NLPs. The loop ends when the exact eigenvalue check over *every* configuration holds to
:data:`CONVERGED`; the result is then re-verified by re-analysis of the sized robot.
Warm start: the convex (fixed-inertia) optimum, its torques raised at fixed gears until the
re-analysed design is feasible where that converges (:meth:`NlpSizing.restore`); when caps make
the LP infeasible, the robot's own motors and gears. IPOPT works on the logarithms of the
variables, with requirement rows relative to the joint bound. An infeasible verdict is never
IPOPT's alone: a per-joint feasibility problem (least relative violation of each joint) either
finds a feasible design, which restarts the sizing, or gives the design of least violation, whose
most violated joint and configuration the result reports. Note that a fixed-inertia optimum says
little about feasibility with growing rotors: a joint's demand grows with ``G^2 J(m) ~
G^2 m^(5/3.5)`` faster than its torque ``G m`` once the rotor dominates, so high requirements
may need far smaller gear ratios than the robot's, or be unreachable.
"""

from __future__ import annotations

import time
from dataclasses import replace
from typing import Any

import casadi as ca
import numpy as np

from isodesign.analysis.faces import as_faces, weighted_forms
from isodesign.arrays import FloatArray
from isodesign.description.task import Task
from isodesign.sizing.affine import AffineTerms
from isodesign.sizing.candidate_rows import envelope_rows
from isodesign.sizing.coefficients import requirement_coefficients, with_wrench
from isodesign.sizing.nlp.motors import MotorFamily
from isodesign.sizing.objectives import objective_form
from isodesign.sizing.outcome.shortfall import coefficient_terms
from isodesign.sizing.problem import SizingProblem

CONVERGED = 1e-9
"""Largest relative violation (over all configurations) accepted as converged [-]."""
SAFETY = 1e-8
"""Relative torque reserve of the NLP rows, so IPOPT's own feasibility tolerance never leaves
a requirement violated [-]."""
ACTIVE_BAND = 0.1
"""Rows whose requirement is within this fraction of the bound enter the active set."""
LIMIT_TOLERANCE = 1e-6
"""Relative distance to a variable bound under which a motor or gear counts as at its limit."""
GEAR_SPEED_MARGIN = 1.0
"""Factor on the speed-limited gear ratio bound (1: the limit exactly)."""
PHASE1_MARGIN = 1e-3
"""The feasibility problem stops improving once every requirement holds with this relative
reserve (its variable ``s`` is bounded below by ``-PHASE1_MARGIN``) [-]."""
PHASE1_TIE_BREAK = 1e-6
"""Weight of the sizing objective in the feasibility problem (breaks ties only) [-]."""
PHASE1_AGREEMENT = 1e-6
"""The feasibility rounds end when the exact largest violation is within this of the active
set's [-]."""
RESTORE_STEPS = 60
"""Most torque-raising steps of :meth:`NlpSizing.restore`."""
RESTORE_OVERSHOOT = 1e-9
"""Relative excess of each restoring step over the violation it removes [-]."""
RESTORE_WITHIN = 1e-4
"""An outer loop that ends this close to feasible is finished by restoration [-]."""


class _Rows:
    """The active set: per (config, joint, face) the eigenvector cuts collected so far."""

    def __init__(self) -> None:
        self.cuts: dict[tuple[int, int, int], list[FloatArray]] = {}

    def add(self, key: tuple[int, int, int], cut: FloatArray | None) -> None:
        cuts = self.cuts.setdefault(key, [])
        if cut is not None and not any(abs(abs(float(c @ cut)) - 1.0) < 1e-12 for c in cuts):
            cuts.append(cut)

    def __len__(self) -> int:
        return sum(1 + len(c) for c in self.cuts.values())


class NlpSizing:
    """The NLP over a study's configurations (see the module docstring).

    Args:
        problem: The sizing problem (robot, requirements, costs, caps, shared motors, options).
        affine: The affine basis of the robot's operational terms at the configurations.
    """

    gear_lo: FloatArray
    gear_hi: FloatArray
    """The range of each joint's gear ratio over the robot's [-]."""

    def __init__(self, problem: SizingProblem, affine: AffineTerms):
        self._motors(problem)
        robot, spec, weights, levels = problem.robot, problem.spec, self.weights, self.levels
        n = robot.dof
        self.affine = affine
        self.row_groups = n
        regular = ~affine.base.singular
        self.q_base = as_faces(affine.base).weighted_forms(weights)
        self.q_basis = weighted_forms(affine.velocity_forms, weights, Task())
        hi = spec.nlp.gear_ratio_range[1]
        speed = problem.motor_speed_limits()
        if levels.e > 0 and np.any(regular):
            joint_speed = affine.joint_speeds(levels.e, weights)
            with np.errstate(divide="ignore"):
                limit = GEAR_SPEED_MARGIN * speed / joint_speed / self.gear0
            self.gear_hi = np.minimum(self.gear_hi, limit)
        self.joint_speed_limited = self.gear_hi < hi * (1 - 1e-12)
        # the convex sizing's candidate rows at the robot's own inertias seed the active set
        kept = np.flatnonzero(regular)
        # the force and moment terms are kinematics alone: one evaluation serves every design
        self.statics = with_wrench(requirement_coefficients(affine.base, weights), robot, levels)
        self.wrench = np.broadcast_to(self.statics.wrench_torque(levels), affine.base.gravity.shape)
        envelope = envelope_rows(self.statics.take(kept), levels)
        self.candidates = (kept[envelope.config], envelope.joint, envelope.face)

    def _motors(self, problem: SizingProblem) -> None:
        """The problem's motors as the program starts from them, shared by every form of the
        rows: the robot's gears, rotor inertias and motor torques, the smallest motor each
        carrying link allows, costs, caps, shared motors and the gear-ratio range."""
        robot, spec = problem.robot, problem.spec
        self.robot, self.levels, self.spec = robot, problem.levels, spec
        self.config_ids, self.weights = problem.config_ids, problem.weights
        self.family: MotorFamily = spec.nlp.motors
        self.gear0 = np.abs(robot.gear_ratios)
        self.baseline = problem.baseline
        self.motor0 = self.baseline / self.gear0
        self.rotor0 = robot.rotor_inertias
        # Motor i sits on link i-1 (joint 1's on the base, which carries anything).
        carrier = np.array([np.inf] + [j.inertial.mass for j in robot.joints[:-1]])
        self.smallest_motor = self.family.smallest_torque(self.motor0, carrier) / self.motor0
        self.cost, self.caps, self.lower = problem.cost, problem.caps, problem.lower_bounds
        self.groups = [list(g) for g in problem.shared_motors]
        lo, hi = spec.nlp.gear_ratio_range
        self.gear_lo = lo * np.ones(robot.dof)
        self.gear_hi = hi * np.ones(robot.dof)

    def variable_bounds(self) -> tuple[FloatArray, FloatArray]:
        """Bounds of ``x = [m / m0, |G| / |G0|]``."""
        n = self.robot.dof
        lo, hi = self.spec.nlp.motor_torque_range
        motor_lo = np.minimum(np.maximum(lo, self.smallest_motor * (1 + 1e-9)), hi)
        return (
            np.concatenate([motor_lo, self.gear_lo]),
            np.concatenate([np.full(n, hi), np.maximum(self.gear_hi, self.gear_lo)]),
        )

    def at_limits(self, x: FloatArray) -> tuple[np.ndarray, np.ndarray]:
        """(n,) joints whose motor torque, and whose gear ratio, sits at a variable bound."""
        n = self.robot.dof
        lbx, ubx = self.variable_bounds()
        near = (x <= lbx * (1 + LIMIT_TOLERANCE)) | (x >= ubx * (1 - LIMIT_TOLERANCE))
        return near[:n], near[n:]

    def diagnose(self, x: FloatArray) -> tuple[int, int, str]:
        """The (1-based joint, configuration) most violated at ``x``, and a message."""
        violation, _, _ = self.exact(x)
        flat = int(np.nanargmax(np.max(violation, axis=-1)))
        row, joint = (int(i) for i in np.unravel_index(flat, violation.shape[:2]))
        motor_limit, gear_limit = self.at_limits(x)
        limits = [f"joint {j + 1} gear ratio" for j in np.flatnonzero(gear_limit)]
        limits += [f"joint {j + 1} motor torque" for j in np.flatnonzero(motor_limit)]
        hint = f"; at their range limits: {', '.join(limits)}" if limits else ""
        coefficients = requirement_coefficients(self.affine.at(self.pi(x)), self.weights)
        terms = coefficient_terms(coefficients, self.levels, row, joint).text()
        config = int(self.config_ids[row])
        return (
            joint + 1,
            config,
            f"IPOPT found no feasible design; at the design of least violation the "
            f"requirement of joint {joint + 1} at configuration {config} is the most "
            f"violated ({float(np.max(violation[row, joint])):.3g} relative, {terms}){hint}",
        )

    # ----- the design as a function of the variables (numpy or CasADi) --------------------
    def design(self, x):
        """(motor torque, |G|, joint bound, rotor inertia, added motor mass) from ``x``."""
        n = self.robot.dof
        numeric = isinstance(x, np.ndarray)
        const = (lambda v: v) if numeric else ca.DM
        motor0, rotor0 = const(self.motor0), const(self.rotor0)
        motor = motor0 * x[:n]
        gear = const(self.gear0) * x[n:]
        rotor = self.family.rotor_inertia(motor, motor0, rotor0)
        added = self.family.added_mass(motor, motor0)
        return motor, gear, gear * motor, rotor, added

    def pi(self, x):
        _, gear, _, rotor, added = self.design(x)
        if isinstance(x, np.ndarray):
            return np.concatenate([gear**2 * rotor, added[1:]])
        return ca.vertcat(gear**2 * rotor, added[1:])

    # ----- exact check over every configuration --------------------------------------------
    def exact(self, x: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(N, n, 2) relative violations ``(required - tau) / tau`` (upper, lower face), and
        the extreme eigenvectors (N, n, 6) of ``Qhat`` for the upper and lower faces."""
        op = self.affine.at(self.pi(x))
        _, _, tau, _, _ = self.design(x)
        coefficients = replace(
            requirement_coefficients(op, self.weights),
            force=self.statics.force,
            moment=self.statics.moment,
        )
        forms = as_faces(op).weighted_forms(self.weights)
        regular = ~op.singular
        values, vectors = np.linalg.eigh(
            0.5 * (forms[regular] + np.swapaxes(forms[regular], -1, -2))
        )
        del values
        upper = np.zeros(forms.shape[:3])
        lower = np.zeros(forms.shape[:3])
        upper[regular] = vectors[..., :, -1]
        lower[regular] = vectors[..., :, 0]
        violation = np.stack(
            [
                (coefficients.required_upper(self.levels) - tau) / tau,
                (coefficients.required_lower(self.levels) - tau) / tau,
            ],
            axis=-1,
        )
        return violation, upper, lower

    # ----- one NLP over the active set -----------------------------------------------------
    def _solve(
        self, rows: _Rows, x0: FloatArray, *, phase1: bool = False
    ) -> tuple[FloatArray, dict[str, Any]]:
        """One IPOPT solve over the active set ``rows`` from ``x0``.

        IPOPT works on ``y = log x``: motor torques may span ``1e-3 .. 1e3`` of the robot's and
        the log keeps every variable O(1) (and turns ``tau = G m``, ``G^2 J(m)`` into
        exponentials of affine functions). Requirement rows are *relative*,
        ``1 - demand / tau >= SAFETY`` — the measure of :meth:`exact`.

        With ``phase1`` the problem is the feasibility problem ``min sum_i s_i`` subject to
        ``demand / tau_i - 1 <= s_i`` (joint i's largest relative violation),
        ``s_i >= -PHASE1_MARGIN``: its optimum says how close designs within the ranges come to
        the requirements, joint by joint, so the joint it leaves most violated is the one no
        design can satisfy (a single ``max`` would leave the other joints anywhere below it).
        Returns the ratio variables ``x`` (and, with ``phase1``, ``s`` appended) and IPOPT's stats.
        """
        n = self.robot.dof
        y = ca.SX.sym("y", 2 * n)
        x = ca.exp(y)
        groups = self.row_groups
        s = ca.SX.sym("s", groups) if phase1 else ca.DM.ones(groups) * -SAFETY
        motor, _, tau, _, _ = self.design(x)
        g_terms = self._design_rows(rows, x, s, tau)
        count = sum(t.shape[0] for t in g_terms)
        lbg, ubg = [np.zeros(count)], [np.full(count, np.inf)]
        for term, lower, upper in self._limit_rows(y, tau):
            g_terms.append(term)
            lbg.append(lower)
            ubg.append(upper)
        objective = objective_form("nlp", self.spec.objective)(self, motor, tau)
        lbx, ubx = self.variable_bounds()
        y_lo, y_hi = np.log(lbx), np.log(ubx)
        y0 = np.log(np.clip(x0[: 2 * n], lbx, ubx))
        variables = y
        if phase1:
            variables = ca.vertcat(y, s)
            # The objective only breaks ties among the designs of least violation.
            objective = ca.sum1(s) + PHASE1_TIE_BREAK * objective
            y_lo = np.append(y_lo, np.full(groups, -PHASE1_MARGIN))
            y_hi = np.append(y_hi, np.full(groups, np.inf))
            start, _, _ = self.exact(np.exp(y0))
            worst = np.nanmax(np.where(np.isnan(start), -np.inf, start), axis=(0, 2))
            y0 = np.append(y0, np.maximum(worst, 0.0) + 1.0)
        problem = {"x": variables, "f": objective, "g": ca.vertcat(*g_terms)}
        result, stats = self._ipopt(
            problem, y0, (y_lo, y_hi), (np.concatenate(lbg), np.concatenate(ubg))
        )
        x_out = np.clip(np.exp(result[: 2 * n]), lbx, ubx)
        if phase1:
            x_out = np.append(x_out, result[2 * n :])
        return x_out, stats

    def _design_rows(self, rows: _Rows, x, s, tau) -> list:
        """The requirement rows of the active set at the symbolic variables ``x``."""
        return self._requirement_rows(rows, self.pi(x) - self.affine.nominal, s, tau)

    def _requirement_rows(self, rows: _Rows, pi_delta, s, tau) -> list:
        """The relative requirement rows ``s_j - demand / tau_j + 1 >= 0`` of the active set
        (norms and gravity), and of each eigenvector cut (with its velocity term)."""
        a, b, e2 = self.levels.a, self.levels.b, self.levels.e2
        base, basis = self.affine.base, self.affine
        keys = list(rows.cuts)
        if not keys:
            return []
        k_idx = np.array([k for k, _, _ in keys])
        j_idx = np.array([j for _, j, _ in keys])
        sign = np.array([1.0 if f == 0 else -1.0 for _, _, f in keys])
        rv0 = base.reflected[k_idx, j_idx, :3]
        rw0 = base.reflected[k_idx, j_idx, 3:]
        bv = np.moveaxis(basis.reflected[:, k_idx, j_idx, :3], 0, -1)  # (R, 3, P)
        bw = np.moveaxis(basis.reflected[:, k_idx, j_idx, 3:], 0, -1)
        rv = ca.reshape(
            ca.DM(rv0.reshape(-1)) + ca.DM(bv.reshape(-1, bv.shape[-1])) @ pi_delta, 3, -1
        )
        rw = ca.reshape(
            ca.DM(rw0.reshape(-1)) + ca.DM(bw.reshape(-1, bw.shape[-1])) @ pi_delta, 3, -1
        )
        norm_v = ca.sqrt(ca.sum1(rv**2)).T
        norm_w = ca.sqrt(ca.sum1(rw**2)).T
        gravity = (
            ca.DM(base.gravity[k_idx, j_idx]) + ca.DM(basis.gravity[:, k_idx, j_idx].T) @ pi_delta
        )
        demand = a * norm_v + b * norm_w + ca.DM(sign) * gravity + ca.DM(self.wrench[k_idx, j_idx])
        tau_rows = tau[j_idx.tolist()]
        terms = [s[j_idx.tolist()] - demand / tau_rows + 1.0]
        cut_rows = [r for r, key in enumerate(keys) for _ in rows.cuts[key]]
        if cut_rows and e2 > 0:
            cr = np.array(cut_rows)
            u = np.array([u for key in keys for u in rows.cuts[key]])
            kk, jj = k_idx[cr], j_idx[cr]
            c0 = np.einsum("rj,rjk,rk->r", u, self.q_base[kk, jj], u)
            c1 = np.einsum("rj,prjk,rk->rp", u, self.q_basis[:, kk, jj], u)
            velocity = ca.DM(c0) + ca.DM(c1) @ pi_delta
            cut_demand = demand[cr.tolist()] + e2 * ca.DM(sign[cr]) * velocity
            terms.append(s[jj.tolist()] - cut_demand / tau_rows[cr.tolist()] + 1.0)
        return terms

    def _limit_rows(self, y, tau) -> list[tuple[object, FloatArray, FloatArray]]:
        """(row, lower, upper) of the caps and lower bounds on ``tau`` (relative) and of the
        shared motors (equal motor torques, in logarithms)."""
        limits: list[tuple[object, FloatArray, FloatArray]] = []
        capped = np.flatnonzero(np.isfinite(self.caps))
        if capped.size:
            cap = ca.DM(self.caps[capped])
            limits.append(
                (
                    (tau[capped.tolist()] - cap) / cap,
                    np.full(capped.size, -np.inf),
                    np.zeros(capped.size),
                )
            )
        floored = np.flatnonzero(self.lower > 0)
        if floored.size:
            floor = ca.DM(self.lower[floored])
            limits.append(
                (
                    (tau[floored.tolist()] - floor) / floor,
                    np.zeros(floored.size),
                    np.full(floored.size, np.inf),
                )
            )
        for group in self.groups:
            for other in group[1:]:
                offset = float(np.log(self.motor0[other] / self.motor0[group[0]]))
                limits.append((y[other] - y[group[0]] + offset, np.zeros(1), np.zeros(1)))
        return limits

    def _ipopt(
        self,
        problem: dict[str, Any],
        start: FloatArray,
        bounds: tuple[FloatArray, FloatArray],
        row_bounds: tuple[FloatArray, FloatArray],
    ) -> tuple[FloatArray, dict[str, Any]]:
        """IPOPT on ``problem`` from ``start``: the variables found and IPOPT's stats (with the
        solve's wall time)."""
        options: dict[str, Any] = {
            "ipopt.print_level": 0,
            "print_time": False,
            "ipopt.sb": "yes",
            "ipopt.tol": self.spec.nlp.tolerance,
            "ipopt.constr_viol_tol": self.spec.nlp.tolerance,
            "ipopt.max_iter": self.spec.nlp.max_iterations,
            "ipopt.mu_strategy": "adaptive",
        }
        solver = ca.nlpsol("sizing", "ipopt", problem, options)
        began = time.perf_counter()
        solution = solver(
            x0=start, lbx=bounds[0], ubx=bounds[1], lbg=row_bounds[0], ubg=row_bounds[1]
        )
        stats = dict(solver.stats())
        stats["solve_time"] = time.perf_counter() - began
        return np.asarray(solution["x"], dtype=float).reshape(-1), stats

    # ----- feasibility restoration ---------------------------------------------------------
    def restore(self, x: FloatArray) -> FloatArray | None:
        """Raise motor torques at fixed gears until the exact check holds everywhere.

        Each step multiplies joint ``i``'s motor torque by ``1 + v_i``, ``v_i`` its largest
        relative violation: exact at fixed inertias, and a fixed point when rotor inertia and
        carried mass grow with the torque slower than the demand they add. Returns the feasible
        ``x``, or None when the steps diverge, stall or run into a cap or a range limit.
        """
        return self._restore(x, lambda violation: np.nanmax(violation, axis=(0, 2)))

    def _restore(self, x: FloatArray, per_joint_of) -> FloatArray | None:
        """:meth:`restore` with ``per_joint_of(violation)`` the (n,) largest violation of
        each joint."""
        n = self.robot.dof
        x = x.copy()
        _, ubx = self.variable_bounds()
        for _ in range(RESTORE_STEPS):
            violation, _, _ = self.exact(x)
            per_joint = per_joint_of(violation)
            if not np.all(np.isfinite(per_joint)):
                return None
            if np.all(per_joint <= 0.0):
                _, _, tau, _, _ = self.design(x)
                return x if np.all(tau <= self.caps * (1 + LIMIT_TOLERANCE)) else None
            factor = 1.0 + np.maximum(per_joint, 0.0) * (1.0 + RESTORE_OVERSHOOT)
            factor += RESTORE_OVERSHOOT * (per_joint > 0)
            for group in self.groups:
                factor[group] = np.max(factor[group])
            step = x[:n] * factor
            if np.any(step > ubx[:n] * (1 + 1e-12)):
                return None
            x[:n] = step
        return None

    def _outer(
        self, x: FloatArray, *, phase1: bool
    ) -> tuple[str, FloatArray, float, dict[str, Any], list[dict[str, Any]]]:
        """Outer rounds (cuts and active set) of the sizing NLP, or of its feasibility problem.

        Returns (status, x, largest exact relative violation, last IPOPT stats, per-round log).
        """
        rows = _Rows()
        log: list[dict[str, Any]] = []
        status, violation_max = "solver_error", np.inf
        stats: dict[str, Any] = {}
        for _ in range(self.spec.nlp.max_rounds):
            violation, upper, lower = self.exact(x)
            self._grow(rows, violation, upper, lower)
            candidate, stats = self._solve(rows, x, phase1=phase1)
            return_status = str(stats.get("return_status", ""))
            solved = stats.get("success", False) or return_status == "Solved_To_Acceptable_Level"
            log.append(
                {
                    "phase": "feasibility" if phase1 else "sizing",
                    "rows": len(rows),
                    "iterations": int(stats.get("iter_count", 0)),
                    "solve_time": float(stats["solve_time"]),
                    "ipopt_status": return_status,
                }
            )
            if not solved and not phase1:
                status = "infeasible" if "Infeasible" in return_status else "solver_error"
                break
            x = candidate[: x.size]
            violation, _, _ = self.exact(x)
            violation_max = float(np.nanmax(violation))
            log[-1]["max_relative_violation"] = violation_max
            if phase1:
                # Feasible found, or the active set already holds the least violation.
                target = float(np.max(candidate[x.size :]))
                status = "optimal" if solved else "solver_error"
                if violation_max <= 0.0 or violation_max <= target + PHASE1_AGREEMENT:
                    break
                continue
            if violation_max <= CONVERGED:
                status = "optimal"
                break
            status = "optimal_inaccurate"
        return status, x, violation_max, stats, log

    def solve(self, warm: FloatArray) -> tuple[str, FloatArray, dict[str, Any]]:
        """Sizing from the warm start ``warm`` (variables ``[m/m0, |G|/|G0|]``).

        1. The warm start is made feasible if raising torques at fixed gears can do so
           (:meth:`restore`), since IPOPT reaches an optimum far more reliably from a feasible
           point than it proves infeasibility from an infeasible one.
        2. The outer loop of the sizing NLP; a result within the cut approximation's rounding
           of feasible is finished by :meth:`restore`.
        3. Should IPOPT fail or declare the problem infeasible, the feasibility problem (least
           largest relative violation) decides: a feasible design restarts step 2; otherwise the
           problem is infeasible, and the design of least violation — not IPOPT's last iterate —
           names the joint and configuration responsible.
        """
        restored = self.restore(warm)
        x = warm.copy() if restored is None else restored
        status, x_out, violation_max, stats, log = self._outer(x, phase1=False)
        if status not in ("optimal", "optimal_inaccurate"):
            phase_status, x_feasible, shortfall, _, phase_log = self._outer(x, phase1=True)
            log += phase_log
            if phase_status == "optimal" and shortfall <= 0.0:
                status, x_out, violation_max, stats, more = self._outer(x_feasible, phase1=False)
                log += more
                if status not in ("optimal", "optimal_inaccurate"):
                    # The feasibility problem's design meets the requirements: keep it.
                    status, x_out, violation_max = "optimal_inaccurate", x_feasible, shortfall
            elif phase_status == "optimal":
                status, x_out, violation_max = "infeasible", x_feasible, shortfall
            else:
                x_out = x_feasible if np.isfinite(shortfall) else x_out
                violation_max = shortfall
        if status == "optimal_inaccurate" and violation_max <= RESTORE_WITHIN:
            polished = self.restore(x_out)
            if polished is not None:
                x_out, violation_max = polished, float(np.nanmax(self.exact(polished)[0]))
                status = "optimal"
        self.history = [
            (int(r["rows"]), float(r.get("max_relative_violation", np.nan)), int(r["iterations"]))
            for r in log
        ]
        info = {
            "rounds": len(log),
            "iterations": sum(int(r["iterations"]) for r in log),
            "solve_time": sum(float(r["solve_time"]) for r in log),
            "active_rows": int(log[-1]["rows"]) if log else 0,
            "ipopt_status": str(stats.get("return_status", "")),
            "max_relative_violation": violation_max,
            "feasibility_phase": any(r["phase"] == "feasibility" for r in log),
        }
        return status, x_out[: 2 * self.robot.dof], info

    def _grow(
        self, rows: _Rows, violation: FloatArray, upper: FloatArray, lower: FloatArray
    ) -> None:
        near = violation >= -ACTIVE_BAND
        near[self.candidates] = True
        near &= ~self.affine.base.singular[:, None, None]
        worst = np.nanargmax(violation, axis=0)  # (n, 2): keep each joint's worst configuration
        for j in range(violation.shape[1]):
            for f in range(2):
                near[worst[j, f], j, f] = True
        for k, j, f in zip(*np.nonzero(near), strict=True):
            cut = upper[k, j] if f == 0 else lower[k, j]
            rows.add((int(k), int(j), int(f)), cut if self.levels.e > 0 else None)


def cost_objective(nlp: NlpSizing, motor, tau):
    """``min_cost``: cost of the joint-side bounds relative to the robot's own."""
    del motor
    return ca.dot(ca.DM(nlp.cost), tau) / float(nlp.cost @ nlp.baseline)


def mass_objective(nlp: NlpSizing, motor, tau):
    """``min_mass``: total motor mass relative to the robot's own motors."""
    del tau
    nominal = float(np.sum(nlp.family.mass(nlp.motor0, nlp.motor0)))
    return ca.sum1(nlp.family.mass(motor, ca.DM(nlp.motor0))) / nominal
