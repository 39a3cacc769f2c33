"""The ``nlp`` sizing method: motors, gear ratios and carried motor masses under IPOPT.

Warm-started from the convex (fixed-inertia) optimum; :class:`isodesign.sizing.nlp.program.NlpSizing`
holds the problem and its solution loop.
"""

from __future__ import annotations

import time

import numpy as np

from isodesign.dynamics.compiled import evaluate_operational
from isodesign.sizing.affine import affine_terms
from isodesign.sizing.coefficients import requirement_coefficients, with_wrench
from isodesign.sizing.convex.per_joint import ConvexSizing
from isodesign.sizing.nlp.program import NlpSizing
from isodesign.sizing.nlp.proof import prove_joint
from isodesign.sizing.outcome.result import MotorChoice, SizingResult
from isodesign.sizing.outcome.solution import SizingSolution
from isodesign.sizing.problem import SizingProblem

SOLVER = "IPOPT (CasADi, exact derivatives)"


def _proven(nlp: NlpSizing, x: np.ndarray, message: str) -> tuple[str, str, str | None]:
    """``infeasible`` only with a per-joint proof (:mod:`isodesign.sizing.nlp.proof`); otherwise
    the search failed: ``solver_error``."""
    violation, _, _ = nlp.exact(x)
    per_joint = np.nanmax(violation, axis=(0, 2))
    tried = []
    for joint in np.argsort(-per_joint):
        if per_joint[joint] <= 0:
            break
        proof = prove_joint(nlp, int(joint), x)
        tried.append(proof)
        if proof.proven:
            text = (
                f"proven: no motor torque and gear ratio within the ranges give joint "
                f"{proof.joint} the torque it needs at configurations "
                f"{[int(nlp.config_ids[k]) for k in proof.configs]} "
                f"(per-joint convex bound, {proof.cells} cells)"
            )
            return "infeasible", f"{message}; {text}", text
    joints = ", ".join(str(p.joint) for p in tried) or "none"
    text = (
        "not proven infeasible: the per-joint convex bound does not exclude every motor and "
        f"gear of joint(s) {joints}; IPOPT may have missed a feasible design"
    )
    return "solver_error", f"{message}; {text}", None


def size_nlp(problem: SizingProblem) -> SizingResult:
    """Nonlinear sizing of ``problem`` (see :mod:`isodesign.sizing.nlp.program`)."""
    started = time.perf_counter()
    if problem.spec.exclude is not None:
        op = evaluate_operational(problem.robot, problem.q)
        problem, _ = problem.excluding(op.jacobian_conditioning)
    robot, spec, levels, n = problem.robot, problem.spec, problem.levels, problem.dof
    affine = affine_terms(robot, problem.q)
    coefficients = with_wrench(
        requirement_coefficients(affine.base, problem.weights), robot, levels
    )
    convex = ConvexSizing.from_problem(problem, coefficients)
    warm = convex.min_cost(levels)
    manifest = problem.manifest("nlp", SOLVER)
    manifest.update(
        warm_start={"status": warm.status, "objective_value": warm.objective},
        motor_family=spec.nlp.motors.model_dump(),
        link_masses=spec.nlp.motors.link_mass_assumption(),
    )
    if not warm.found and (warm.status != "infeasible" or "singular" in warm.message):
        return SizingResult.from_solution(problem, warm, manifest=manifest, started=started)
    nlp = NlpSizing(problem, affine)
    if warm.found:
        x0 = np.concatenate(
            [warm.torque_bound / np.abs(robot.gear_ratios) / nlp.motor0, np.ones(n)]
        )
    else:
        # Infeasible with the present motors and gears (caps): other gears may still work.
        x0 = np.ones(2 * n)
    wall = time.perf_counter()
    status, x, info = nlp.solve(x0)
    wall = time.perf_counter() - wall
    motor, gear, tau, rotor, added = nlp.design(x)
    masses = nlp.family.mass(motor, nlp.motor0)
    manifest.update(
        rounds=info["rounds"],
        active_rows=info["active_rows"],
        ipopt_status=info["ipopt_status"],
        max_relative_violation=info["max_relative_violation"],
        feasibility_phase=info["feasibility_phase"],
        speed_limited_gears=[int(j) + 1 for j in np.flatnonzero(nlp.joint_speed_limited)],
        total_motor_mass_kg=float(np.sum(masses)),
    )
    objective = float(np.sum(masses)) if spec.objective == "min_mass" else float(convex.cost @ tau)
    found = status in ("optimal", "optimal_inaccurate")
    joint, config = None, None
    message = f"IPOPT: {info['ipopt_status']} after {info['rounds']} round(s)"
    if not found:
        joint, config, message = nlp.diagnose(x)
        if status == "infeasible":
            status, message, proof = _proven(nlp, x, message)
            manifest["proof"] = proof
    motor_limit, gear_limit = nlp.at_limits(x)
    manifest.update(
        motor_torque_at_range_limit=[int(j) + 1 for j in np.flatnonzero(motor_limit)],
        gear_ratio_at_range_limit=[int(j) + 1 for j in np.flatnonzero(gear_limit)],
    )
    solution = SizingSolution(
        status=status,
        torque_bound=tau if found else np.full(n, np.nan),
        levels=levels,
        objective=objective if found else np.nan,
        iterations=int(info["iterations"]),
        solve_time=float(info["solve_time"]),
        wall_time=wall,
        message=message,
        limiting_joint=joint,
        limiting_config=config,
    )
    motors = MotorChoice(
        gear_ratio=gear,
        rotor_inertia=rotor,
        carried_mass=np.concatenate([added[1:], [0.0]]),
        motor_mass=masses,
        at_variable_limit=motor_limit | gear_limit,
    )
    return SizingResult.from_solution(
        problem, solution, manifest=manifest, started=started, motors=motors
    )
