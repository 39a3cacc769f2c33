"""Sizing benchmark: convex sizing over 20,000 PUMA 560 configurations, the NLP over 2,000.

Targets (2 cores): convex < 10 s, NLP < 2 min. Run ``python benchmarks/bench_sizing.py``
(``--convex N`` and ``--nlp N`` change the counts). Prints the times of each stage.
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np

from isodesign.description import load_robot
from isodesign.sizing.convex import ConvexSizing
from isodesign.sizing.requirements import (
    RequirementLevels,
    operational_terms,
    requirement_coefficients,
)
from isodesign.sizing.run import size_design
from isodesign.sizing.spec import SizingSpec

REQUIREMENTS = {"a_iso": 2.0, "b_iso": 5.0, "e_max": 0.5}
MIN_CONDITIONING = 0.05
"""Sizing for isotropy near singular configurations asks for unbounded torque: keep regular ones."""


def configurations(robot, count: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    limits = robot.joint_limits
    q = rng.uniform(limits[:, 0], limits[:, 1], size=(3 * count, robot.dof))
    op = operational_terms(robot, q)
    return q[np.flatnonzero(op.jacobian_conditioning > MIN_CONDITIONING)[:count]]


def bench_convex(robot, q: np.ndarray) -> None:
    levels = RequirementLevels(REQUIREMENTS["a_iso"], REQUIREMENTS["b_iso"], REQUIREMENTS["e_max"])
    start = time.perf_counter()
    op = operational_terms(robot, q)
    terms = time.perf_counter() - start
    start = time.perf_counter()
    coefficients = requirement_coefficients(op)
    coefficient_time = time.perf_counter() - start
    sizing = ConvexSizing(coefficients, gear_ratios=robot.gear_ratios, baseline=robot.torque_upper)
    start = time.perf_counter()
    first = sizing.min_cost(levels)
    build_solve = time.perf_counter() - start
    start = time.perf_counter()
    again = sizing.min_cost(levels.scaled(1.2))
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
    print(f"  coefficients (eigvalsh) {coefficient_time:8.3f} s")
    print(
        f"  min_cost build + solve  {build_solve:8.3f} s  ({first.status}, {first.iterations} it)"
    )
    print(f"  min_cost DPP re-solve   {resolve:8.3f} s  ({again.status})")
    print(
        f"  max_scale build + solve {max_scale:8.3f} s  ({budget.status}, t = {budget.scale:.4g})"
    )
    print(f"  size_design end to end  {end_to_end:8.3f} s  ({result.status}, re-verified)")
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
    operational_terms(robot, np.zeros((1, robot.dof)) + 0.3)  # compile / load the cache once
    bench_convex(robot, configurations(robot, args.convex, seed=1))
    bench_nlp(robot, configurations(robot, args.nlp, seed=2))


if __name__ == "__main__":
    main()
