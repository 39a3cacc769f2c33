"""Sizing benchmark: convex sizing over 20,000 PUMA 560 configurations, the NLP over 2,000.

Targets (2 cores): convex < 10 s, NLP < 2 min. Run ``python benchmarks/bench_sizing.py``
(``--convex N`` and ``--nlp N`` change the counts). Prints the times of each stage.

The ``min_cost`` LP is timed as ``lp_min_cost`` (cvxpy + Clarabel on the candidate rows); a
study's ``min_cost`` returns the same optimum from its closed form without a solver
(``bench_sizing_stage.py`` times that stage).
"""

from __future__ import annotations

import argparse
import time
import warnings

import cvxpy as cp
import numpy as np

from isodesign.description import load_robot
from isodesign.dynamics.compiled import evaluate_operational
from isodesign.sizing.coefficients import RequirementLevels, requirement_coefficients
from isodesign.sizing.convex.per_joint import ConvexSizing
from isodesign.sizing.run import size_design
from isodesign.sizing.sizing_block import SizingSpec

REQUIREMENTS = {"a_iso": 2.0, "b_iso": 5.0, "e_max": 0.5}
MIN_CONDITIONING = 0.05
"""Sizing for isotropy near singular configurations asks for unbounded torque: keep regular ones."""


def configurations(robot, count: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    limits = robot.joint_limits
    q = rng.uniform(limits[:, 0], limits[:, 1], size=(3 * count, robot.dof))
    op = evaluate_operational(robot, q)
    return q[np.flatnonzero(op.jacobian_conditioning > MIN_CONDITIONING)[:count]]


def full_lp(coefficients, levels: RequirementLevels) -> tuple[float, str, np.ndarray | None]:
    """The straightforward LP over every row (bounds scaled by their median requirement):
    (build + solve time [s], Clarabel's status, bounds)."""
    start = time.perf_counter()
    c, n = coefficients, coefficients.dof
    typical = np.abs(c.gravity) + c.linear + c.angular + c.velocity_upper + c.velocity_lower
    unit = np.maximum(np.median(typical, axis=0), 1e-9)
    x = cp.Variable(n)
    rows = np.ones((c.count, 1)) @ cp.reshape(x, (1, n), order="C")
    constraints = [
        x >= 0,
        rows >= (c.gravity + c.dynamic_upper(levels)) / unit,
        rows >= (-c.gravity + c.dynamic_lower(levels)) / unit,
    ]
    problem = cp.Problem(cp.Minimize(unit @ x), constraints)
    try:
        problem.solve(solver=cp.CLARABEL)
    except cp.SolverError as error:
        return time.perf_counter() - start, f"error: {error}", None
    bound = None if x.value is None else np.asarray(x.value) * unit
    return time.perf_counter() - start, str(problem.status), bound


def compare_with_full_lp(robot, q: np.ndarray, label: str) -> None:
    levels = RequirementLevels(REQUIREMENTS["a_iso"], REQUIREMENTS["b_iso"], REQUIREMENTS["e_max"])
    coefficients = requirement_coefficients(evaluate_operational(robot, q))
    start = time.perf_counter()
    mine = ConvexSizing(coefficients, gear_ratios=robot.gear_ratios).lp_min_cost(levels)
    candidate = time.perf_counter() - start
    full, status, bound = full_lp(coefficients, levels)
    gap = "n/a" if bound is None else f"{np.max(np.abs(bound / mine.torque_bound - 1)):.1e}"
    print(f"min_cost LP, {label}: {len(q)} configurations, {12 * len(q)} rows")
    print(
        f"  candidate rows          {candidate:8.3f} s  ({mine.status}, "
        f"{mine.details.get('lp_rows')} rows, {mine.details.get('fallback') or 'LP'})"
    )
    print(f"  full LP (cvxpy)         {full:8.3f} s  ({status}); ratio {full / candidate:.1f}x")
    print(f"  max relative difference of the bounds {gap}")


def bench_convex(robot, q: np.ndarray) -> None:
    levels = RequirementLevels(REQUIREMENTS["a_iso"], REQUIREMENTS["b_iso"], REQUIREMENTS["e_max"])
    start = time.perf_counter()
    op = evaluate_operational(robot, q)
    terms = time.perf_counter() - start
    start = time.perf_counter()
    coefficients = requirement_coefficients(op)
    coefficient_time = time.perf_counter() - start
    sizing = ConvexSizing(coefficients, gear_ratios=robot.gear_ratios, baseline=robot.torque_upper)
    start = time.perf_counter()
    first = sizing.lp_min_cost(levels)
    build_solve = time.perf_counter() - start
    start = time.perf_counter()
    again = sizing.lp_min_cost(levels.scaled(1.2))
    resolve = time.perf_counter() - start
    closed = np.max(np.abs(first.torque_bound / sizing.closed_form(levels) - 1))
    start = time.perf_counter()
    budget = sizing.max_scale(levels, 40.0)
    max_scale = time.perf_counter() - start
    spec = SizingSpec.model_validate({"requirements": REQUIREMENTS})
    start = time.perf_counter()
    result = size_design(spec, robot, q)
    end_to_end = time.perf_counter() - start
    print(f"convex sizing, {len(q)} configurations ({6 * 2 * len(q)} LP rows)")
    print(f"  operational terms       {terms:8.3f} s")
    print(f"  coefficients            {coefficient_time:8.3f} s")
    print(
        f"  min_cost build + solve  {build_solve:8.3f} s  ({first.status}, {first.iterations} it)"
    )
    print(f"  min_cost DPP re-solve   {resolve:8.3f} s  ({again.status})")
    print(
        f"  max_scale build + solve {max_scale:8.3f} s  ({budget.status}, t = {budget.scale:.4g})"
    )
    print(f"  size_design end to end  {end_to_end:8.3f} s  ({result.status}, re-verified)")
    m = result.manifest
    print(f"  LP rows used            {m['lp_rows']} of {m['full_rows']}")
    print(f"  max relative gap to the closed form {closed:.2e}")


def bench_nlp(robot, q: np.ndarray) -> None:
    spec = SizingSpec.model_validate(
        {
            "requirements": REQUIREMENTS,
            "method": "nlp",
            "objective": "min_mass",
            "nlp": {"gear_ratio_range": [0.2, 5.0], "motor_speed_max": 300.0},
        }
    )
    start = time.perf_counter()
    result = size_design(spec, robot, q)
    total = time.perf_counter() - start
    m = result.manifest
    print(f"NLP sizing (min motor mass, free gears), {len(q)} configurations")
    print(f"  end to end              {total:8.3f} s  ({result.status}: {result.message})")
    print(
        f"  IPOPT                   {m['solve_time_s']:8.3f} s  ({m['iterations']} it, {m['rounds']} rounds, {m['active_rows']} active rows)"
    )
    print(
        f"  motor mass {m['total_motor_mass_kg']:.3f} kg; worst re-analysed margin {m.get('worst_relative_margin')}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--convex", type=int, default=20_000)
    parser.add_argument("--nlp", type=int, default=2_000)
    args = parser.parse_args()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        robot = load_robot("puma560", tool=[0.0, 0.0, 0.1524])
    evaluate_operational(robot, np.zeros((1, robot.dof)) + 0.3)  # compile / load the cache once
    regular = configurations(robot, args.convex, seed=1)
    compare_with_full_lp(robot, regular, "regular configurations")
    rng = np.random.default_rng(11)
    limits = robot.joint_limits
    anywhere = rng.uniform(limits[:, 0], limits[:, 1], size=(args.convex, robot.dof))
    compare_with_full_lp(robot, anywhere, "random over the joint range")
    bench_convex(robot, regular)
    bench_nlp(robot, configurations(robot, args.nlp, seed=2))


if __name__ == "__main__":
    main()
