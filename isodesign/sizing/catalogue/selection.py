"""``method: catalogue``: choose one catalogue drive per joint, exactly, and re-analyse it.

Steps: the affine basis of the operational terms at the study's configurations; per joint the
candidate parts (``allowed``, the parts with every rating a requirement needs
(:mod:`isodesign.sizing.catalogue.ratings`), the joint-speed limit at operational speed ``e``,
then the necessary condition over the box of carried masses, tip to base); the exact branch and bound
(:mod:`isodesign.sizing.catalogue.search`); the selected robot — torque bounds, gear ratios,
rotor inertias and, unless ``motors_in_links``, each drive's mass as a point mass at its joint's
origin on the link before it — re-analysed at every configuration; the bill of materials
(``bom.csv``, the selection's only per-joint table: it writes no ``sizing.csv``).
"""

from __future__ import annotations

import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.errors import ConfigError
from isodesign.sizing.affine import affine_terms
from isodesign.sizing.catalogue.catalogue_keys import check_catalogue, load_spec_catalogue
from isodesign.sizing.catalogue.feasibility import JointCheck
from isodesign.sizing.catalogue.joint_requirements import joint_rows
from isodesign.sizing.catalogue.parts import Catalogue, Part
from isodesign.sizing.catalogue.ratings import DATASHEET_RATINGS, RatingUse
from isodesign.sizing.catalogue.search import JointCandidates, SearchOutcome, select
from isodesign.sizing.contracts import CatalogueObjective
from isodesign.sizing.objectives import objective_form
from isodesign.sizing.outcome.result import MotorChoice, SizingResult
from isodesign.sizing.outcome.solution import SizingSolution
from isodesign.sizing.problem import SizingProblem
from isodesign.sizing.sizing_block import SizingSpec


def catalogue_for(
    spec: SizingSpec, study_dir: str | Path | None, robot: RobotDescription
) -> Catalogue:
    """Load and check the spec's catalogue for ``robot`` (bad input raises :class:`ConfigError`).

    The selection chooses rotary drives, so every joint must be revolute (the joint counts and
    tasks it serves are declared with the method in :mod:`isodesign.sizing.objectives`).
    """
    prismatic = [i + 1 for i, j in enumerate(robot.joints) if j.kind != "revolute"]
    if prismatic:
        raise ConfigError(
            f"catalogue selection chooses rotary drives; joint(s) {prismatic} are prismatic",
            key="sizing.method",
        )
    catalogue = load_spec_catalogue(spec, study_dir)
    check_catalogue(spec, catalogue, robot.dof)
    return catalogue


def allowed_parts(spec: SizingSpec, catalogue: Catalogue, dof: int) -> list[np.ndarray]:
    """Per joint the catalogue indices it may use."""
    index = {name: i for i, name in enumerate(catalogue.names())}
    everything = np.arange(len(catalogue.parts))
    allowed = spec.allowed or {}
    return [
        np.array([index[p] for p in allowed[j + 1]]) if j + 1 in allowed else everything
        for j in range(dof)
    ]


def part_mass(parts: tuple[Part, ...]) -> FloatArray:
    """The ``min_mass`` objective of each part [kg]."""
    return np.array([p.mass for p in parts])


def part_cost(parts: tuple[Part, ...]) -> FloatArray:
    """The ``min_cost`` objective of each part (the catalogue's cost)."""
    return np.array([p.cost for p in parts])


def candidates(
    rows, parts: tuple[Part, ...], allowed: list[np.ndarray], speeds: FloatArray,
    objective: FloatArray, carries_masses: bool, ratings: RatingUse = DATASHEET_RATINGS,
) -> tuple[JointCandidates, ...]:  # fmt: skip
    """Per joint, tip to base: the parts with the ratings needed, speed filter, then the box
    necessary condition."""
    n = len(allowed)
    mass = np.array([p.mass for p in parts])
    inertia = np.array([p.reflected_inertia for p in parts])
    torque = ratings.peak(parts)
    holding = ratings.holding_torque(parts)
    speed = np.array([p.speed_limit for p in parts])
    eligible = np.array([ratings.lacking(p) is None for p in parts])
    result: list[JointCandidates | None] = [None] * n
    for j in range(n - 1, -1, -1):
        keep = allowed[j][eligible[allowed[j]]]
        keep = keep[speed[keep] >= speeds[j]]
        keep = keep[np.lexsort((keep, objective[keep]))]
        beyond = [c for c in result[j + 1 :] if c is not None]
        if carries_masses:
            low = np.array([np.min(c.mass) if c.parts.size else 0.0 for c in beyond])
            high = np.array([np.max(c.mass) if c.parts.size else 0.0 for c in beyond])
        else:
            low = high = np.zeros(n - 1 - j)
        check = JointCheck(
            rows[j], inertia[keep], torque[keep], 0.5 * (low + high),
            None if holding is None else holding[keep],
        )  # fmt: skip
        possible = check.possible(low, high) if keep.size else np.zeros(0, bool)
        keep, check = keep[possible], check.subset(possible)
        result[j] = JointCandidates(keep, objective[keep], mass[keep], check)
    return tuple(result)  # type: ignore[arg-type]


def carried_masses(parts: list[Part], carries_masses: bool) -> FloatArray:
    """(n,) mass on each link [kg]: link i carries drive i+1 (the last link nothing)."""
    n = len(parts)
    if not carries_masses:
        return np.zeros(n)
    return np.array([p.mass for p in parts[1:]] + [0.0])


def size_catalogue(problem: SizingProblem) -> SizingResult:
    """Select the catalogue drives of ``problem.robot`` meeting its requirements everywhere."""
    from isodesign.sizing.catalogue.bom import infeasible_message

    started = time.perf_counter()
    spec, robot, levels = problem.spec, problem.robot, problem.levels
    n = robot.dof
    catalogue = catalogue_for(spec, problem.study_dir, robot)
    parts = catalogue.parts
    carries = not spec.motors_in_links
    ratings = RatingUse.from_spec(spec)
    form: CatalogueObjective = objective_form("catalogue", spec.objective)
    objective = form(parts)
    allowed = allowed_parts(spec, catalogue, n)
    affine = affine_terms(robot, problem.q)
    problem, keep = problem.excluding(affine.base.jacobian_conditioning)
    if not np.all(keep):
        affine = affine_terms(robot, problem.q)
    ids = problem.config_ids
    manifest = problem.manifest("catalogue", "branch and bound, tip to base (exact)")
    manifest.update(
        catalogue=list(catalogue.files),
        parts=len(parts),
        motors_in_links=spec.motors_in_links,
        service_factors=ratings.factors(),
        holding=ratings.holding,
        ineligible_parts=ratings.ineligible(parts),
        combinations=float(np.prod([float(a.size) for a in allowed])),
    )
    singular = np.flatnonzero(affine.base.singular)
    if singular.size:
        solution = SizingSolution.failure(
            "infeasible", n, levels,
            f"configuration {int(ids[singular[0]])} is singular: no drive meets a requirement "
            "there",
            config=int(ids[singular[0]]),
        )  # fmt: skip
        return SizingResult.from_solution(problem, solution, manifest=manifest, started=started)
    stage = time.perf_counter()
    rows = joint_rows(affine, levels, problem.weights)
    speeds = affine.joint_speeds(levels.e, problem.weights)
    joints = candidates(rows, parts, allowed, speeds, objective, carries, ratings)
    outcome = select(joints, carries_masses=carries, max_nodes=spec.max_nodes)
    search_time = time.perf_counter() - stage
    manifest.update(
        search_status=outcome.status,
        nodes=outcome.nodes,
        part_checks=outcome.part_checks,
        exact_eigenvalues=int(sum(c.check.exact_eigenvalues for c in joints)),
        candidates_per_joint=[int(c.parts.size) for c in joints],
        search_time_s=search_time,
    )
    if outcome.choice is None:
        if outcome.status == "infeasible":
            joint, config, message = infeasible_message(
                outcome, rows, speeds, allowed, parts, carries, ids, ratings
            )
            solution = SizingSolution.failure(
                "infeasible", n, levels, message, joint=joint + 1, config=config
            )
        else:
            solution = SizingSolution.failure(
                outcome.status, n, levels,
                f"the search stopped after {outcome.nodes} partial selections without a proof "
                "(raise sizing.max_nodes)",
            )  # fmt: skip
        return SizingResult.from_solution(problem, solution, manifest=manifest, started=started)
    chosen = [parts[i] for i in outcome.choice]
    return _selected(
        problem, chosen, outcome, speeds, manifest, ratings, started=started,
        search_time=search_time,
    )  # fmt: skip


def _selected(
    problem: SizingProblem,
    chosen: list[Part],
    outcome: SearchOutcome,
    speeds: FloatArray,
    manifest: dict[str, object],
    ratings: RatingUse,
    *,
    started: float,
    search_time: float,
) -> SizingResult:
    """The result of the selection ``chosen`` found in ``search_time`` [s]: the selected robot
    re-analysed, with its bill of materials as the table of record."""
    from isodesign.sizing.catalogue.bom import bill_of_materials

    levels, carries = problem.levels, not problem.spec.motors_in_links
    solution = SizingSolution(
        status="optimal",
        torque_bound=ratings.peak(chosen),
        levels=levels,
        objective=outcome.objective,
        iterations=outcome.nodes,
        solve_time=search_time,
        wall_time=search_time,
        message=f"exact selection over {manifest['combinations']:.3g} combinations "
        f"({outcome.nodes} partial selections expanded)",
    )
    motors = MotorChoice(
        gear_ratio=np.array([p.gear_ratio for p in chosen]),
        rotor_inertia=np.array([p.rotor_inertia for p in chosen]),
        carried_mass=carried_masses(chosen, carries),
        motor_mass=np.array([p.mass for p in chosen]),
    )
    result = SizingResult.from_solution(
        problem, solution, manifest=manifest, started=started, motors=motors
    )
    if result.robot is None:
        return result
    tables, totals = bill_of_materials(
        result.robot, problem.q, levels, problem.weights, chosen, speeds, problem.config_ids,
        ratings,
    )  # fmt: skip
    result.tables.update(tables)
    result.manifest.update(totals)
    # bom.csv is the table of record: the convex sizing.csv's cost, caps and lower bounds mean
    # nothing for a choice among parts, so a selection writes none
    return replace(result, table=None)
