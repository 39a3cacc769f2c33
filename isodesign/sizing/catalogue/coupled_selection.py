"""``method: catalogue`` when faces couple joints: a redundant arm, or a reduced task.

The same method as :mod:`isodesign.sizing.catalogue.selection` on the zonotope's faces
(:mod:`isodesign.analysis.faces`): the joint-space basis at the study's configurations
(:class:`~isodesign.sizing.catalogue.coupled_rows.JointSpaceBasis`), per joint the allowed
parts without the dominated ones, the exact depth-first search over boxes of drives
(:mod:`isodesign.sizing.catalogue.coupled_search`), then the selected robot re-analysed and its
bill of materials, as for any selection. Each joint's speed limit is checked against the joint
speeds of the analysis's inverse at the selection's own inertias, inside the exact check.
"""

from __future__ import annotations

import time

import numpy as np

from isodesign.analysis.faces import task_conditioning
from isodesign.dynamics.terms import SINGULARITY_TOLERANCE
from isodesign.errors import ConfigError
from isodesign.sizing.catalogue.coupled_rows import CoupledCheck, joint_space_basis
from isodesign.sizing.catalogue.coupled_search import (
    CoupledCandidates,
    coupled_candidates,
    select_coupled,
)
from isodesign.sizing.catalogue.parts import Catalogue
from isodesign.sizing.catalogue.ratings import RatingUse
from isodesign.sizing.catalogue.selected import catalogue_manifest, selected_result
from isodesign.sizing.outcome.result import SizingResult
from isodesign.sizing.outcome.solution import SizingSolution
from isodesign.sizing.problem import SizingProblem
from isodesign.sizing.sizing_block import SizingSpec

SOLVER = "branch and bound over boxes of drives, base to tip (exact)"
MAX_COMBINATIONS = 1e5
"""Most combinations the coupled search takes on without an explicit ``sizing.max_nodes``: its
box bound is loose when the other joints' parts range widely, so a full catalogue on a 7-joint
arm (41^7 combinations) may not finish; a shortlist per joint (``allowed``) keeps it exact and
quick."""


def part_table(catalogue: Catalogue) -> dict[str, np.ndarray]:
    """Each part's mass [kg], reflected inertia [kg*m^2], torque bound [N*m] and speed limit
    [rad/s], as the search reads them."""
    parts = catalogue.parts
    return {
        "mass": np.array([p.mass for p in parts]),
        "inertia": np.array([p.reflected_inertia for p in parts]),
        "torque": np.array([p.torque_bound for p in parts]),
        "speed": np.array([p.speed_limit for p in parts]),
    }


def infeasible_text(joints: tuple[CoupledCandidates, ...], problem: SizingProblem) -> str:
    """Why no combination works: a joint none of whose parts survives, or the coupling."""
    empty = [j + 1 for j, c in enumerate(joints) if c.parts.size == 0]
    if empty:
        return (
            f"no combination of the allowed parts meets the requirements: joint {empty[0]} has "
            "no part that can meet them whatever the other joints get (proved over the boxes "
            "of the other joints' parts)"
        )
    return (
        "no combination of the allowed parts meets the requirements at every configuration "
        f"({problem.robot.task} task: every face couples several joints, so no single joint "
        "is responsible)"
    )


def _check_ratings(ratings: RatingUse, cycles: bool) -> None:
    """The coupled search meets the accelerations with the repeated peak only: refuse what it
    would leave unchecked rather than report a design that may break a rating."""
    unchecked = [
        key
        for key, asked in (
            ("sizing.requirements.holding", ratings.holding),
            ("sizing.requirements.duty_cycles", cycles),
            ("sizing.service_factors", ratings.factors() != RatingUse().factors()),
        )
        if asked
    ]
    if unchecked:
        raise ConfigError(
            "the catalogue selection checks holding, duty cycles and service factors only where "
            "faces do not couple joints (a non-redundant arm with the full task); here it checks "
            "the repeated peak alone: leave the key out, or size with method convex (its "
            "rated-torque report covers holding and the cycles)",
            key=unchecked[0],
        )


def _check_size(joints: tuple[CoupledCandidates, ...], spec: SizingSpec) -> None:
    """Refuse, in one line, a search too large to finish unless ``max_nodes`` is set."""
    counts = [int(c.parts.size) for c in joints]
    total = float(np.prod([float(c) for c in counts]))
    if total > MAX_COMBINATIONS and "max_nodes" not in spec.model_fields_set:
        raise ConfigError(
            f"the catalogue selection of an arm whose faces couple joints searches "
            f"{'x'.join(map(str, counts))} = {total:.3g} combinations, more than it finishes "
            f"quickly ({MAX_COMBINATIONS:.0e}): shortlist parts per joint with sizing.allowed, "
            "or set sizing.max_nodes to search anyway",
            key="sizing.allowed",
        )


def size_coupled(
    problem: SizingProblem,
    catalogue: Catalogue,
    objective: np.ndarray,
    allowed: list[np.ndarray],
    started: float,
    ratings: RatingUse,
) -> SizingResult:
    """Select the drives of ``problem`` (faces coupling joints; see the module docstring)."""
    robot, spec, levels, n = problem.robot, problem.spec, problem.levels, problem.dof
    _check_ratings(ratings, bool(problem.duty_cycles))
    if levels.wrench:
        raise ConfigError(
            "a wrench requirement (f, m) is not supported by the catalogue selection when faces "
            "couple joints (a redundant arm or a reduced task); size it with method convex",
            key="sizing.requirements",
        )
    carries = not spec.motors_in_links
    basis = joint_space_basis(robot, problem.q)
    conditioning = task_conditioning(basis.jacobian[:, list(robot.task.rows)])
    problem, keep = problem.excluding(conditioning)
    if not np.all(keep):
        basis = joint_space_basis(robot, problem.q)
        conditioning = conditioning[keep]
    manifest = catalogue_manifest(problem, catalogue, allowed, SOLVER, ratings)
    singular = np.flatnonzero(~(conditioning >= SINGULARITY_TOLERANCE))
    ids = problem.config_ids
    if singular.size:
        solution = SizingSolution.failure(
            "infeasible", n, levels,
            f"configuration {int(ids[singular[0]])} is singular for task {robot.task}: no drive "
            "meets a requirement there",
            config=int(ids[singular[0]]),
        )  # fmt: skip
        return SizingResult.from_solution(problem, solution, manifest=manifest, started=started)
    stage = time.perf_counter()
    table = part_table(catalogue)
    joints = tuple(coupled_candidates(allowed[j], objective, table) for j in range(n))
    _check_size(joints, spec)
    check = CoupledCheck(basis, robot.task, levels, problem.weights)
    outcome, filtered = select_coupled(
        joints, check, carries_masses=carries, max_nodes=spec.max_nodes
    )
    search_time = time.perf_counter() - stage
    manifest.update(
        search_status=outcome.status,
        nodes=outcome.nodes,
        part_checks=outcome.part_checks,
        boxes_refuted_or_kept=check.boxes,
        combinations_checked=check.combinations,
        candidates_per_joint=[int(c.parts.size) for c in filtered],
        search_time_s=search_time,
    )
    if outcome.choice is None:
        message = (
            infeasible_text(filtered, problem)
            if outcome.status == "infeasible"
            else f"the search stopped after {outcome.nodes} partial selections without a proof "
            "(raise sizing.max_nodes)"
        )
        solution = SizingSolution.failure(outcome.status, n, levels, message)
        return SizingResult.from_solution(problem, solution, manifest=manifest, started=started)
    chosen = [catalogue.parts[i] for i in outcome.choice]
    pi = np.concatenate(
        [[p.reflected_inertia for p in chosen], [p.mass if carries else 0.0 for p in chosen[1:]]]
    )
    _, speeds = check.exact(pi[None], ratings.peak(chosen)[None], np.full((1, n), np.inf))
    return selected_result(
        problem, chosen, outcome, speeds[0], manifest, ratings,
        started=started, search_time=search_time,
    )  # fmt: skip
