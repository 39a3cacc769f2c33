"""``method: catalogue``: choose one catalogue drive per joint, exactly, and re-analyse it.

API: :func:`size_catalogue` ``(problem, *, cycles=None, holding=None)``. ``cycles`` are sampled
:class:`~isodesign.duty.trajectory.Trajectory` objects (generated or logged) every drive must
carry within its ratings (None: ``problem.duty_cycles``, with ``problem.friction``); ``holding``
requires gravity with the payload at every configuration within the rated torque (None:
``sizing.requirements.holding``). The selection meets every requirement together, each with its
rating over its service factor (:mod:`isodesign.sizing.catalogue.ratings`): ``a_iso``,
``b_iso``, ``e_max`` with the repeated peak torque; holding with the rated torque; per cycle
its peak ``|tau|`` with the repeated peak, its RMS torque with the rated torque, its peak
``|qd|`` with the speed limit and its cubic-mean torque with the average-torque limit.

Steps: the affine basis of the operational terms at the study's configurations, and of each
joint's torque along each cycle (:mod:`isodesign.sizing.catalogue.cycle_rows`: joint i's torque
depends only on its own drive and the parts beyond it, affine in their inertial parameters, so
the tip-to-base search keeps its proof); per joint the candidate parts (``allowed``, the parts
with every rating a requirement needs, the speed limit against the operational speed ``e`` and
every cycle's speeds, then the necessary condition over the box of carried masses, tip to
base); the exact branch and bound (:mod:`isodesign.sizing.catalogue.search`); the selected
robot — torque bounds, gear ratios, rotor inertias and, unless ``motors_in_links``, each drive's
mass as a point mass at its joint's origin on the link before it — re-analysed at every
configuration and along every cycle; the bill of materials (``bom.csv``, the selection's only
per-joint table: it writes no ``sizing.csv``).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.errors import ConfigError
from isodesign.sizing.affine import affine_terms
from isodesign.sizing.catalogue.catalogue_keys import check_catalogue, load_spec_catalogue
from isodesign.sizing.catalogue.feasibility import JointCheck
from isodesign.sizing.catalogue.joint_requirements import JointRows, joint_rows
from isodesign.sizing.catalogue.parts import Catalogue, Part
from isodesign.sizing.catalogue.ratings import DATASHEET_RATINGS, RatingUse
from isodesign.sizing.catalogue.search import JointCandidates, SearchOutcome, select
from isodesign.sizing.catalogue.selected import catalogue_manifest, selected_result
from isodesign.sizing.coefficients import requirement_coefficients, with_wrench
from isodesign.sizing.contracts import CatalogueObjective
from isodesign.sizing.objectives import objective_form
from isodesign.sizing.outcome.result import SizingResult
from isodesign.sizing.outcome.solution import SizingSolution
from isodesign.sizing.problem import SizingProblem
from isodesign.sizing.sizing_block import SizingSpec

if TYPE_CHECKING:
    from isodesign.duty.trajectory import Trajectory
    from isodesign.sizing.catalogue.cycle_rows import CycleRows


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
    cycles: tuple[tuple[CycleRows, ...], ...] | None = None,
) -> tuple[JointCandidates, ...]:  # fmt: skip
    """Per joint, tip to base: the parts with the ratings needed, the speed filter (the
    operational speed and every cycle's peak ``|qd|``), then the box necessary condition."""
    n = len(allowed)
    cycles = cycles or ((),) * n
    mass = np.array([p.mass for p in parts])
    inertia = np.array([p.reflected_inertia for p in parts])
    bounds = ratings.bounds(parts)
    speed = np.array([p.speed_limit for p in parts])
    eligible = np.array([ratings.lacking(p) is None for p in parts])
    result: list[JointCandidates | None] = [None] * n
    for j in range(n - 1, -1, -1):
        needed = max([speeds[j], *(c.max_speed for c in cycles[j])])
        keep = allowed[j][eligible[allowed[j]]]
        keep = keep[speed[keep] >= needed]
        keep = keep[np.lexsort((keep, objective[keep]))]
        beyond = [c for c in result[j + 1 :] if c is not None]
        if carries_masses:
            low = np.array([np.min(c.mass) if c.parts.size else 0.0 for c in beyond])
            high = np.array([np.max(c.mass) if c.parts.size else 0.0 for c in beyond])
        else:
            low = high = np.zeros(n - 1 - j)
        check = JointCheck(
            rows[j], inertia[keep], bounds.subset(keep), 0.5 * (low + high), ratings.holding,
            cycles[j],
        )  # fmt: skip
        possible = check.possible(low, high) if keep.size else np.zeros(0, bool)
        keep, check = keep[possible], check.subset(possible)
        result[j] = JointCandidates(keep, objective[keep], mass[keep], check)
    return tuple(result)  # type: ignore[arg-type]


def size_catalogue(
    problem: SizingProblem,
    *,
    cycles: Sequence[Trajectory] | None = None,
    holding: bool | None = None,
) -> SizingResult:
    """Select the catalogue drives of ``problem.robot`` meeting its requirements everywhere:
    tip to base for a non-redundant arm, over boxes of drives when faces couple joints
    (:mod:`isodesign.sizing.catalogue.coupled_selection`).

    Args:
        problem: The study's configurations, requirements and ``sizing:`` block.
        cycles: Duty cycles every drive must carry within its ratings; None takes
            ``problem.duty_cycles``.
        holding: Holding the payload at every configuration within the rated torque; None
            takes ``sizing.requirements.holding``.
    """
    from isodesign.analysis.faces import non_redundant

    started = time.perf_counter()
    spec = problem.spec
    cycles = tuple(problem.duty_cycles if cycles is None else cycles)
    catalogue = catalogue_for(spec, problem.study_dir, problem.robot)
    ratings = RatingUse.from_spec(spec, holding=holding, cycles=bool(cycles))
    form: CatalogueObjective = objective_form("catalogue", spec.objective)
    objective = form(catalogue.parts)
    allowed = allowed_parts(spec, catalogue, problem.dof)
    if not non_redundant(problem.robot):
        from isodesign.sizing.catalogue.coupled_selection import size_coupled

        return size_coupled(problem, catalogue, objective, allowed, started, ratings)
    return _size_per_joint(problem, catalogue, objective, allowed, started, ratings, cycles)


def _size_per_joint(
    problem: SizingProblem,
    catalogue: Catalogue,
    objective: FloatArray,
    allowed: list[np.ndarray],
    started: float,
    ratings: RatingUse,
    cycles: tuple[Trajectory, ...],
) -> SizingResult:
    """The tip-to-base selection of a non-redundant arm."""
    robot, levels, parts = problem.robot, problem.levels, catalogue.parts
    affine = affine_terms(robot, problem.q)
    problem, keep = problem.excluding(affine.base.jacobian_conditioning)
    if not np.all(keep):
        affine = affine_terms(robot, problem.q)
    manifest = catalogue_manifest(
        problem, catalogue, allowed, "branch and bound, tip to base (exact)", ratings, cycles
    )
    singular = np.flatnonzero(affine.base.singular)
    if singular.size:
        config = int(problem.config_ids[singular[0]])
        solution = SizingSolution.failure(
            "infeasible", robot.dof, levels,
            f"configuration {config} is singular: no drive meets a requirement there",
            config=config,
        )  # fmt: skip
        return SizingResult.from_solution(problem, solution, manifest=manifest, started=started)
    stage = time.perf_counter()
    selection = _search(problem, affine, parts, allowed, objective, ratings, cycles)
    search_time = time.perf_counter() - stage
    outcome, joints = selection.outcome, selection.joints
    manifest.update(
        search_status=outcome.status,
        nodes=outcome.nodes,
        part_checks=outcome.part_checks,
        exact_eigenvalues=int(sum(c.check.exact_eigenvalues for c in joints)),
        candidates_per_joint=[int(c.parts.size) for c in joints],
        search_time_s=search_time,
    )
    if outcome.choice is None:
        solution = _failure(problem, selection, parts, allowed, ratings)
        return SizingResult.from_solution(problem, solution, manifest=manifest, started=started)
    chosen = [parts[i] for i in outcome.choice]
    return selected_result(
        problem, chosen, outcome, selection.speeds, manifest, ratings, cycles,
        started=started, search_time=search_time,
    )  # fmt: skip


@dataclass(frozen=True, eq=False)
class _Selection:
    """What the search saw and proved."""

    rows: tuple[JointRows, ...]
    cycles: tuple[tuple[CycleRows, ...], ...]
    speeds: FloatArray
    joints: tuple[JointCandidates, ...]
    outcome: SearchOutcome
    fastest: np.ndarray
    """(n,) per joint, the configuration row where the operational speed asks the most."""


def _search(
    problem: SizingProblem, affine, parts: tuple[Part, ...], allowed: list[np.ndarray],
    objective: FloatArray, ratings: RatingUse, cycles: tuple[Trajectory, ...],
) -> _Selection:  # fmt: skip
    """The requirement rows, the cycles' rows, the candidates and the exact search."""
    from isodesign.sizing.catalogue.cycle_rows import cycle_rows

    carries, levels = not problem.spec.motors_in_links, problem.levels
    statics = with_wrench(
        requirement_coefficients(affine.base, problem.weights), problem.robot, levels
    )
    rows = joint_rows(affine, levels, problem.weights, statics.wrench_torque(levels))
    along = cycle_rows(problem.robot, cycles, problem.friction)
    speeds = affine.joint_speeds(problem.levels.e, problem.weights)
    joints = candidates(rows, parts, allowed, speeds, objective, carries, ratings, along)
    outcome = select(joints, carries_masses=carries, max_nodes=problem.spec.max_nodes)
    fastest = affine.fastest_rows(problem.weights)
    return _Selection(rows, along, speeds, joints, outcome, fastest)


def _failure(
    problem: SizingProblem, selection: _Selection, parts: tuple[Part, ...],
    allowed: list[np.ndarray], ratings: RatingUse,
) -> SizingSolution:  # fmt: skip
    """The failed solution: proved infeasible (with the diagnosis) or stopped without proof."""
    from isodesign.sizing.catalogue.diagnosis import infeasible_message

    n, levels, outcome = problem.dof, problem.levels, selection.outcome
    if outcome.status != "infeasible":
        return SizingSolution.failure(
            outcome.status, n, levels,
            f"the search stopped after {outcome.nodes} partial selections without a proof "
            "(raise sizing.max_nodes)",
        )  # fmt: skip
    joint, config, message = infeasible_message(
        outcome, selection.rows, selection.speeds, allowed, parts,
        not problem.spec.motors_in_links, problem.config_ids, ratings, selection.cycles,
        selection.fastest,
    )  # fmt: skip
    return SizingSolution.failure("infeasible", n, levels, message, joint=joint + 1, config=config)
