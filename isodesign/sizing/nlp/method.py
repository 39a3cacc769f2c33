"""The ``nlp`` sizing method: motors, gear ratios and carried motor masses under IPOPT.

Warm-started from the convex (fixed-inertia) optimum; :class:`isodesign.sizing.nlp.program.NlpSizing`
holds the problem and its solution loop.
"""

from __future__ import annotations

import time

import numpy as np

from isodesign.analysis.faces import non_redundant
from isodesign.dynamics.compiled import evaluate_operational
from isodesign.sizing.affine import affine_terms
from isodesign.sizing.coefficients import requirement_coefficients, sizing_faces, with_wrench
from isodesign.sizing.convex.per_joint import ConvexSizing
from isodesign.sizing.nlp.program import NlpSizing
from isodesign.sizing.nlp.proof import prove_joint
from isodesign.sizing.outcome.result import MotorChoice, SizingResult
from isodesign.sizing.outcome.solution import SizingSolution
from isodesign.sizing.problem import SizingProblem

SOLVER = "IPOPT (CasADi, exact derivatives)"
SPEED_TOLERANCE = 1e-6
"""Relative excess of a motor speed over its limit accepted in a found design [-]."""


def _proven(nlp: NlpSizing, x: np.ndarray, message: str) -> tuple[str, str, str | None]:
    """``infeasible`` only with a per-joint proof (:mod:`isodesign.sizing.nlp.proof`); otherwise
    the search failed: ``solver_error``. The per-joint proof serves a non-redundant arm only:
    where faces couple joints the verdict stays ``solver_error``."""
    if not non_redundant(nlp.robot):
        text = (
            "not proven infeasible: the faces couple joints, so no per-joint bound applies; "
            "IPOPT may have missed a feasible design"
        )
        return "solver_error", f"{message}; {text}", None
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


def _speed_shortfall(nlp: NlpSizing, x: np.ndarray, status: str) -> tuple[int, str] | None:
    """Where the joint speeds move with the inertias (faces that couple joints), the found
    design's motor speeds checked against their limits: the first joint (from 1) beyond its
    limit and a message, or None."""
    from isodesign.sizing.nlp.coupled import CoupledNlpSizing

    if not isinstance(nlp, CoupledNlpSizing) or not nlp.speed_rows:
        return None
    if status not in ("optimal", "optimal_inaccurate"):
        return None
    needed = nlp.joint_speeds(x)
    over = np.flatnonzero(needed > nlp.speed * (1 + SPEED_TOLERANCE))
    if over.size == 0:
        return None
    j = int(over[0])
    return j + 1, (
        f"the design found needs motor speed {needed[j]:.4g} rad/s at joint {j + 1}, above its "
        f"limit {nlp.speed[j]:.4g} rad/s"
    )


def _warm_start(problem: SizingProblem) -> tuple[SizingProblem, SizingSolution, NlpSizing]:
    """The problem (excluded configurations dropped), the convex (fixed-inertia) optimum and
    the NLP: per joint for a non-redundant arm, over the zonotope's faces otherwise."""
    robot, levels = problem.robot, problem.levels
    coupled = not non_redundant(robot)
    if problem.spec.exclude is not None:
        conditioning = (
            sizing_faces(robot, problem.q).jacobian_conditioning
            if coupled
            else evaluate_operational(robot, problem.q).jacobian_conditioning
        )
        problem, _ = problem.excluding(conditioning)
    if coupled:
        from isodesign.sizing.convex.facets import FacetSizing
        from isodesign.sizing.nlp.coupled import CoupledNlpSizing

        nlp: NlpSizing = CoupledNlpSizing(problem)
        faces = sizing_faces(robot, problem.q)
        coefficients = requirement_coefficients(faces, problem.weights)
        warm = FacetSizing.from_problem(problem, coefficients).min_cost(levels)
        return problem, warm, nlp
    affine = affine_terms(robot, problem.q)
    coefficients = with_wrench(
        requirement_coefficients(affine.base, problem.weights), robot, levels
    )
    warm = ConvexSizing.from_problem(problem, coefficients).min_cost(levels)
    return problem, warm, NlpSizing(problem, affine)


def size_nlp(problem: SizingProblem) -> SizingResult:
    """Nonlinear sizing of ``problem`` (see :mod:`isodesign.sizing.nlp.program`)."""
    started = time.perf_counter()
    problem, warm, nlp = _warm_start(problem)
    robot, spec, levels, n = problem.robot, problem.spec, problem.levels, problem.dof
    manifest = problem.manifest("nlp", SOLVER)
    manifest.update(
        warm_start={"status": warm.status, "objective_value": warm.objective},
        motor_family=spec.nlp.motors.model_dump(),
        link_masses=spec.nlp.motors.link_mass_assumption(),
    )
    if not warm.found and (warm.status != "infeasible" or "singular" in warm.message):
        return SizingResult.from_solution(problem, warm, manifest=manifest, started=started)
    if warm.found:
        x0 = np.concatenate(
            [warm.torque_bound / np.abs(robot.gear_ratios) / nlp.motor0, np.ones(n)]
        )
    else:
        # Infeasible with the present motors and gears (caps): other gears may still work.
        x0 = np.ones(2 * n)
    if not non_redundant(robot):
        # a face can leave a joint without need (a zero warm bound): start within the ranges
        x0 = np.clip(x0, *nlp.variable_bounds())
    wall = time.perf_counter()
    status, x, info = nlp.solve(x0)
    wall = time.perf_counter() - wall
    shortfall = _speed_shortfall(nlp, x, status)
    if shortfall is not None:
        status = "solver_error"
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
    objective = float(np.sum(masses)) if spec.objective == "min_mass" else float(nlp.cost @ tau)
    found = status in ("optimal", "optimal_inaccurate")
    joint, config = None, None
    message = f"IPOPT: {info['ipopt_status']} after {info['rounds']} round(s)"
    if shortfall is not None:
        joint, message = shortfall
    elif not found:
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
